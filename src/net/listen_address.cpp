#include "listen_address.h"

#include <arpa/inet.h>
#include <dlfcn.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>

#include "pcl_smac/core/error.h"

namespace {
std::mutex g_scope_mutex;               // one scope at a time
std::atomic<const char*> g_host{nullptr};  // the host passive lookups resolve while a scope lives

using GetAddrInfo = int (*)(const char*, const char*, const addrinfo*, addrinfo**);
GetAddrInfo realGetAddrInfo() {
  static const auto real = reinterpret_cast<GetAddrInfo>(::dlsym(RTLD_NEXT, "getaddrinfo"));
  return real;
}
}  // namespace

// Interposes libc's getaddrinfo for the process (the executable's definition wins over the
// shared library's); identical to it unless a ListenAddressScope is alive.
extern "C" int getaddrinfo(const char* node, const char* service, const addrinfo* hints, addrinfo** res) {
  const char* host = g_host.load();
  if (node == nullptr && host != nullptr && hints != nullptr && (hints->ai_flags & AI_PASSIVE)) node = host;
  const GetAddrInfo real = realGetAddrInfo();
  if (!real) return EAI_SYSTEM;
  return real(node, service, hints, res);
}

namespace pcl_smac::net::detail {
namespace {
std::string g_host_storage;
}

ListenAddressScope::ListenAddressScope(const std::string& host) {
  g_scope_mutex.lock();
  g_host_storage = host;
  g_host.store(g_host_storage.c_str());
}

ListenAddressScope::~ListenAddressScope() {
  g_host.store(nullptr);
  g_scope_mutex.unlock();
}

std::string localAddressTowards(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0)
    throw Error("distributed: cannot resolve " + host + ": " + ::gai_strerror(rc));
  std::string address;
  for (addrinfo* a = found; a && address.empty(); a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype, a->ai_protocol);
    if (fd < 0) continue;
    sockaddr_storage local{};
    socklen_t len = sizeof local;
    char text[INET6_ADDRSTRLEN] = {0};
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0 &&
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &len) == 0 &&
        ::getnameinfo(reinterpret_cast<sockaddr*>(&local), len, text, sizeof text, nullptr, 0, NI_NUMERICHOST) == 0)
      address = text;
    ::close(fd);
  }
  ::freeaddrinfo(found);
  if (address.empty()) throw Error("distributed: no local interface reaches " + host + ":" + service);
  return address;
}

}  // namespace pcl_smac::net::detail
