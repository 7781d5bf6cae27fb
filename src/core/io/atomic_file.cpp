#include "pcl_smac/core/io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include "pcl_smac/core/error.h"

namespace pcl_smac {
namespace {

std::string temporaryName(const std::string& path) {
  static thread_local std::mt19937_64 rng(std::random_device{}());
  char suffix[40];
  std::snprintf(suffix, sizeof(suffix), ".tmp-%d-%08llx", static_cast<int>(::getpid()),
                static_cast<unsigned long long>(rng() & 0xFFFFFFFFull));
  return path + suffix;
}

void renameOver(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw fileError(path, std::string("cannot rename temporary file into place: ") + std::strerror(err));
  }
}

}  // namespace

void writeFileAtomic(const std::string& path, const void* data, std::size_t size) {
  const std::string tmp = temporaryName(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw fileError(path, std::string("cannot create output file: ") + std::strerror(errno));
  const char* p = static_cast<const char*>(data);
  std::size_t left = size;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      std::remove(tmp.c_str());
      throw fileError(path, std::string("write failed: ") + std::strerror(err));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw fileError(path, std::string("write failed on close: ") + std::strerror(err));
  }
  renameOver(tmp, path);
}

void writeViaTemporary(const std::string& path,
                       const std::function<bool(const std::string&)>& write_to) {
  const std::string tmp = temporaryName(path);
  bool ok = false;
  try {
    ok = write_to(tmp);
  } catch (const Error&) {
    std::remove(tmp.c_str());
    throw;
  } catch (const std::exception& e) {
    // PCL's writers throw pcl::IOException, whose message does not name the file.
    std::remove(tmp.c_str());
    throw fileError(path, std::string("cannot write output file (directory not writable or disk full?): ") + e.what());
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  std::error_code ec;
  if (!ok || !std::filesystem::exists(tmp, ec)) {
    std::remove(tmp.c_str());
    throw fileError(path, "cannot write output file (directory not writable or disk full?)");
  }
  renameOver(tmp, path);
}

}  // namespace pcl_smac
