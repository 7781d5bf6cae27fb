#include "pcl_smac/core/io/formats.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/error.h"
#include "core/io/pcd_header_check.h"

namespace pcl_smac {
namespace {

// Opens a file after checking it exists and is not a directory; returns its size.
std::ifstream openInput(const std::string& path, const char* what, std::size_t& size) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw fileError(path, std::string(what) + " not found");
  if (std::filesystem::is_directory(path, ec))
    throw fileError(path, std::string("is a directory, expected a ") + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, std::string("cannot open ") + what + ": " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(0, std::ios::beg);
  size = static_cast<std::size_t>(std::max<std::streamoff>(end, 0));
  return in;
}

// Reads a file of fixed-size records (16-byte points, 4-byte labels) after checking
// its size against the record size and the point limit, so an oversized file is
// rejected before anything is allocated.
std::vector<char> readRecords(const std::string& path, const char* what, std::size_t record,
                              const char* layout, const char* noun, const ScanLimits& limits) {
  std::size_t size = 0;
  std::ifstream in = openInput(path, what, size);
  if (size % record != 0)
    throw fileError(path, "size " + std::to_string(size) + " bytes is not a multiple of " +
                              std::to_string(record) + " (" + layout + ")");
  const std::size_t n = size / record;
  if (n > limits.max_points)
    throw fileError(path, "has " + std::to_string(n) + " " + noun + ", more than the limit of " +
                              std::to_string(limits.max_points) +
                              " (raise it with --max-points or PCL_SMAC_MAX_POINTS)");
  std::vector<char> bytes(size);
  if (!bytes.empty() && !in.read(bytes.data(), static_cast<std::streamsize>(size)))
    throw fileError(path, std::string("read error in ") + what + " (file shrank while reading?)");
  return bytes;
}

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& blob, const char* name) {
  for (const auto& f : blob.fields)
    if (f.name == name) return &f;
  return nullptr;
}

float fieldAsFloat(const std::uint8_t* base, const pcl::PCLPointField& f) {
  const std::uint8_t* p = base + f.offset;
  auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return static_cast<float>(v);
  };
  switch (f.datatype) {
    case pcl::PCLPointField::INT8: return load(std::int8_t{});
    case pcl::PCLPointField::UINT8: return load(std::uint8_t{});
    case pcl::PCLPointField::INT16: return load(std::int16_t{});
    case pcl::PCLPointField::UINT16: return load(std::uint16_t{});
    case pcl::PCLPointField::INT32: return load(std::int32_t{});
    case pcl::PCLPointField::UINT32: return load(std::uint32_t{});
    case pcl::PCLPointField::FLOAT32: return load(float{});
    case pcl::PCLPointField::FLOAT64: return load(double{});
    default: return std::numeric_limits<float>::quiet_NaN();
  }
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return ext;
}

}  // namespace

void readBin(const std::string& path, Cloud& cloud, const ScanLimits& limits) {
  const std::vector<char> bytes =
      readRecords(path, "scan file", 16, "float32 x, y, z, remission per point", "points", limits);
  const std::size_t n = bytes.size() / 16;
  Cloud tmp;
  tmp.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float f[4];
    std::memcpy(f, bytes.data() + 16 * i, sizeof(f));
    pcl::PointXYZI& p = tmp[i];
    p.x = f[0];
    p.y = f[1];
    p.z = f[2];
    p.intensity = f[3];
  }
  tmp.width = static_cast<std::uint32_t>(n);
  tmp.height = 1;
  tmp.is_dense = false;
  cloud.swap(tmp);
}

void writeBin(const std::string& path, const Cloud& cloud) {
  std::vector<float> buf(cloud.size() * 4);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    buf[4 * i] = cloud[i].x;
    buf[4 * i + 1] = cloud[i].y;
    buf[4 * i + 2] = cloud[i].z;
    buf[4 * i + 3] = cloud[i].intensity;
  }
  writeFileAtomic(path, buf.data(), buf.size() * sizeof(float));
}

std::vector<std::uint32_t> readLabels(const std::string& path, long long expected_count,
                                      const ScanLimits& limits) {
  std::vector<std::uint32_t> labels;
  readLabels(path, labels, expected_count, limits);
  return labels;
}

void readLabels(const std::string& path, std::vector<std::uint32_t>& labels, long long expected_count,
                const ScanLimits& limits) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw fileError(path, "label file not found");
  if (std::filesystem::is_directory(path, ec)) throw fileError(path, "is a directory, expected a label file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw fileError(path, std::string("cannot open label file: ") + std::strerror(errno));
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
  if (size < 0 || size % 4 != 0) {
    std::fclose(f);
    throw fileError(path, "size " + std::to_string(size) + " bytes is not a multiple of 4 (uint32 labels)");
  }
  const std::size_t n = static_cast<std::size_t>(size) / 4;
  if (n > limits.max_points) {
    std::fclose(f);
    throw fileError(path, "has " + std::to_string(n) + " labels, more than the limit of " +
                              std::to_string(limits.max_points) +
                              " (raise it with --max-points or PCL_SMAC_MAX_POINTS)");
  }
  if (expected_count >= 0 && n != static_cast<std::size_t>(expected_count)) {
    std::fclose(f);
    throw fileError(path, "has " + std::to_string(n) + " labels but its scan has " +
                              std::to_string(expected_count) + " points");
  }
  labels.resize(n);
  const std::size_t got = n ? std::fread(labels.data(), 4, n, f) : 0;
  std::fclose(f);
  if (got != n) throw fileError(path, "read error in label file");
}

void writeLabels(const std::string& path, const std::vector<std::uint32_t>& labels) {
  writeFileAtomic(path, labels.data(), labels.size() * sizeof(std::uint32_t));
}

void toLabelCloud(const Cloud& cloud, const std::vector<std::uint32_t>& labels, LabelCloud& out) {
  if (labels.size() != cloud.size())
    throw Error("toLabelCloud: " + std::to_string(labels.size()) + " labels for " +
                std::to_string(cloud.size()) + " points");
  out.clear();
  out.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out[i].x = cloud[i].x;
    out[i].y = cloud[i].y;
    out[i].z = cloud[i].z;
    out[i].label = labels[i];
  }
  out.header = cloud.header;
  out.width = cloud.width;
  out.height = cloud.height;
  out.is_dense = cloud.is_dense;
}

std::vector<std::uint32_t> labelsOf(const LabelCloud& cloud) {
  std::vector<std::uint32_t> labels(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) labels[i] = cloud[i].label;
  return labels;
}

void readPcd(const std::string& path, Cloud& cloud, const ScanLimits& limits) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw fileError(path, "PCD file not found");
  if (std::filesystem::is_directory(path, ec)) throw fileError(path, "is a directory, expected a PCD file");
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int data_type = 0;
  unsigned int data_idx = 0;
  detail::checkPcdHeader(path, limits);
  // PCL reports some malformed input with exceptions rather than return codes.
  int header_rc = -1;
  try {
    header_rc = reader.readHeader(path, blob, origin, orientation, version, data_type, data_idx);
  } catch (const std::exception& e) {
    throw fileError(path, std::string("not a readable PCD file: ") + e.what());
  }
  if (header_rc < 0) throw fileError(path, "not a readable PCD file (bad header)");
  auto has = [&](const char* name) {
    return std::any_of(blob.fields.begin(), blob.fields.end(),
                       [&](const pcl::PCLPointField& f) { return f.name == name; });
  };
  if (!has("x") || !has("y") || !has("z")) throw fileError(path, "PCD file has no x, y, z fields");
  const std::uint64_t declared = static_cast<std::uint64_t>(blob.width) * blob.height;
  if (declared > limits.max_points)
    throw fileError(path, "declares " + std::to_string(declared) + " points, more than the limit of " +
                              std::to_string(limits.max_points) +
                              " (raise it with --max-points or PCL_SMAC_MAX_POINTS)");
  int read_rc = -1;
  try {
    read_rc = reader.read(path, blob);
  } catch (const std::exception& e) {
    throw fileError(path, std::string("PCD data could not be read: ") + e.what());
  }
  if (read_rc < 0) throw fileError(path, "PCD data could not be read (truncated or corrupt)");
  const pcl::PCLPointField* fx = findField(blob, "x");
  const pcl::PCLPointField* fy = findField(blob, "y");
  const pcl::PCLPointField* fz = findField(blob, "z");
  const pcl::PCLPointField* fi = findField(blob, "intensity");
  if (!fi) fi = findField(blob, "remission");
  if (!fi) fi = findField(blob, "reflectivity");
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (n > limits.max_points)
    throw fileError(path, "has " + std::to_string(n) + " points, more than the limit of " +
                              std::to_string(limits.max_points));
  if (blob.data.size() < n * blob.point_step) throw fileError(path, "PCD data shorter than its header says");
  // Every field we read must lie inside a point record.
  for (const pcl::PCLPointField* f : {fx, fy, fz, fi}) {
    if (!f) continue;
    const std::size_t width = pcl::getFieldSize(f->datatype);
    if (width == 0 || f->count < 1 || std::size_t{f->offset} + width > blob.point_step)
      throw fileError(path, "PCD field '" + f->name + "' does not fit its point record");
  }
  Cloud tmp;
  tmp.resize(n);
  // Fields are converted from whatever numeric type the file uses (Ouster writes uint8
  // or uint16 intensity), which PCL's typed conversion would reject.
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* base = blob.data.data() + i * blob.point_step;
    tmp[i].x = fieldAsFloat(base, *fx);
    tmp[i].y = fieldAsFloat(base, *fy);
    tmp[i].z = fieldAsFloat(base, *fz);
    tmp[i].intensity = fi ? fieldAsFloat(base, *fi) : 0.0f;
  }
  tmp.width = blob.width;
  tmp.height = blob.height;
  tmp.header = blob.header;
  tmp.is_dense = false;
  cloud.swap(tmp);
}

template <typename PointT>
void writePcd(const std::string& path, const pcl::PointCloud<PointT>& cloud, PcdEncoding encoding) {
  writeViaTemporary(path, [&](const std::string& tmp) {
    pcl::PCDWriter writer;
    int rc = 0;
    switch (encoding) {
      case PcdEncoding::Ascii: rc = writer.writeASCII(tmp, cloud); break;
      case PcdEncoding::Binary: rc = writer.writeBinary(tmp, cloud); break;
      case PcdEncoding::BinaryCompressed: rc = writer.writeBinaryCompressed(tmp, cloud); break;
    }
    return rc == 0;
  });
}

template void writePcd<pcl::PointXYZI>(const std::string&, const pcl::PointCloud<pcl::PointXYZI>&, PcdEncoding);
template void writePcd<pcl::PointXYZL>(const std::string&, const pcl::PointCloud<pcl::PointXYZL>&, PcdEncoding);
template void writePcd<pcl::PointXYZRGBL>(const std::string&, const pcl::PointCloud<pcl::PointXYZRGBL>&, PcdEncoding);

void readCloud(const std::string& path, Cloud& cloud, const ScanLimits& limits) {
  const std::string ext = lowerExtension(path);
  if (ext == ".bin") return readBin(path, cloud, limits);
  if (ext == ".pcd") return readPcd(path, cloud, limits);
  throw fileError(path, "unknown scan format '" + ext + "' (expected .bin or .pcd)");
}

bool samePath(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

}  // namespace pcl_smac
