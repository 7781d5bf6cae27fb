#include "core/io/pcd_header_check.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "pcl_smac/core/error.h"

namespace pcl_smac::detail {
namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 20;
constexpr std::uint64_t kMaxFieldCount = 1 << 16;   // per field (descriptors reach ~1400)
constexpr std::uint64_t kMaxPointStep = 1 << 24;    // bytes per point
// binary_compressed uses LZF, which cannot expand data more than ~88:1.
constexpr std::uint64_t kMaxCompressionRatio = 128;

// PCL's readHeader trims each line (boost::trim, i.e. std::isspace) and splits it at
// spaces, tabs and carriage returns; the guard must see the same tokens PCL does.
std::vector<std::string> tokens(const std::string& line) {
  auto space = [](char ch) { return std::isspace(static_cast<unsigned char>(ch)) != 0; };
  std::size_t begin = 0, end = line.size();
  while (begin < end && space(line[begin])) ++begin;
  while (end > begin && space(line[end - 1])) --end;
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = begin; i < end; ++i) {
    const char ch = line[i];
    if (ch == ' ' || ch == '\t' || ch == '\r') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

// The header entries in the order the PCD format prescribes; PCL matches them by prefix.
enum class Entry { Version, Fields, Size, Type, Count, Width, Height, Viewpoint, Points, Data, Other };

Entry entryOf(const std::string& key) {
  auto is = [&](const char* prefix) { return key.rfind(prefix, 0) == 0; };
  if (is("VERSION")) return Entry::Version;
  if (is("FIELDS") || is("COLUMNS")) return Entry::Fields;
  if (is("SIZE")) return Entry::Size;
  if (is("TYPE")) return Entry::Type;
  if (is("COUNT")) return Entry::Count;
  if (is("WIDTH")) return Entry::Width;
  if (is("HEIGHT")) return Entry::Height;
  if (is("VIEWPOINT")) return Entry::Viewpoint;
  if (is("POINTS")) return Entry::Points;
  if (is("DATA")) return Entry::Data;
  return Entry::Other;
}

bool parseUnsigned(const std::string& s, std::uint64_t max, std::uint64_t& value) {
  if (s.empty() || s.size() > 19) return false;
  value = 0;
  for (char ch : s) {
    if (ch < '0' || ch > '9') return false;
    value = value * 10 + static_cast<std::uint64_t>(ch - '0');
  }
  return value <= max;
}

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

void checkPcdHeader(const std::string& path, const ScanLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, std::string("cannot open PCD file: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::uint64_t file_size = static_cast<std::uint64_t>(std::max<std::streamoff>(in.tellg(), 0));
  in.seekg(0, std::ios::beg);

  auto bad = [&](const std::string& what) { return fileError(path, "bad PCD header: " + what); };
  std::vector<std::uint64_t> sizes, counts;
  std::size_t fields = 0;
  bool have_fields = false, have_width = false, have_points = false;
  std::uint64_t width = 0, height = 1, points = 0;
  std::string data_kind;
  std::uint64_t data_offset = 0;
  // PCL's readHeader applies every entry as it comes and keeps reading entries after DATA,
  // up to the first line that is none (a comment or an empty line does not stop it). A SIZE
  // after TYPE shrinks the records but keeps 8-byte types, a second FIELDS resets the
  // fields but not their sizes, a COUNT after POINTS grows the records past the buffer that
  // POINTS sized, and its ascii reader then writes past that buffer (found by
  // fuzz/fuzz_read_pcd under valgrind). So the guard reads the lines exactly as PCL does and
  // accepts each entry at most once, in the format's order, and none after DATA.
  Entry last = Entry::Version;
  bool seen_any = false, seen_size = false, seen_type = false, after_data = false;
  std::uint64_t pos = 0;
  std::size_t line_no = 0;
  std::string line;
  while (std::getline(in, line)) {
    pos = std::min<std::uint64_t>(pos + line.size() + 1, file_size);
    ++line_no;
    const std::string where = "line " + std::to_string(line_no) + ": ";
    if (!after_data && pos > kMaxHeaderBytes) throw bad("no DATA line in the first 1 MiB");
    if (line.empty()) continue;  // PCL skips empty lines, but not blank ones
    const auto t = tokens(line);
    if (!t.empty() && startsWith(t[0], "#")) continue;
    const Entry entry = t.empty() ? Entry::Other : entryOf(t[0]);
    if (entry == Entry::Other) {
      if (after_data) break;  // the data: PCL's header ends here too
      throw bad(where + "not a header entry before DATA (PCL would stop reading the header here)");
    }
    const std::string& key = t[0];
    if (after_data) throw bad(where + "'" + key + "' after DATA (PCL would apply it to the data)");
    if (seen_any && entry <= last) throw bad(where + "'" + key + "' is repeated or out of order");
    last = entry;
    seen_any = true;
    const std::size_t n = t.size() - 1;
    if (entry == Entry::Version || entry == Entry::Viewpoint) continue;
    if (entry == Entry::Fields) {
      fields = n;
      have_fields = true;
      sizes.assign(fields, 4);
      counts.assign(fields, 1);
    } else if (entry == Entry::Size || entry == Entry::Type || entry == Entry::Count) {
      if (!have_fields) throw bad(key + " before FIELDS");
      if (n != fields) throw bad(key + " has " + std::to_string(n) + " entries for " + std::to_string(fields) + " fields");
      if (entry == Entry::Type && !seen_size) throw bad("TYPE without SIZE");
      if (entry == Entry::Count && !seen_type) throw bad("COUNT before SIZE and TYPE");
      for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t v = 0;
        if (entry == Entry::Size) {
          if (!parseUnsigned(t[i + 1], 8, v) || (v != 1 && v != 2 && v != 4 && v != 8))
            throw bad("field size '" + t[i + 1] + "' (expected 1, 2, 4 or 8)");
          sizes[i] = v;
        } else if (entry == Entry::Type) {
          const std::string& type = t[i + 1];
          if (type != "F" && type != "I" && type != "U")
            throw bad("field type '" + type + "' (expected F, I or U)");
          if (type == "F" && sizes[i] != 4 && sizes[i] != 8)
            throw bad("field type F of size " + std::to_string(sizes[i]) + " (expected 4 or 8)");
        } else {
          if (!parseUnsigned(t[i + 1], kMaxFieldCount, v) || v == 0)
            throw bad("field count '" + t[i + 1] + "' (expected 1.." + std::to_string(kMaxFieldCount) + ")");
          counts[i] = v;
        }
      }
      if (entry == Entry::Size) seen_size = true;
      if (entry == Entry::Type) seen_type = true;
    } else {
      // Without a TYPE line PCL keeps FLOAT32 for every field whatever SIZE said.
      if (seen_size && !seen_type) throw bad("SIZE without TYPE");
      if (entry == Entry::Data) {
        if (n < 1) throw bad("DATA without an encoding");
        data_kind = t[1];
        data_offset = pos;
        after_data = true;
        continue;
      }
      std::uint64_t v = 0;
      if (n < 1 || !parseUnsigned(t[1], 0xFFFFFFFFull, v)) throw bad(key + " is not a 32-bit count");
      if (entry == Entry::Width) width = v, have_width = true;
      else if (entry == Entry::Height) height = v;
      else points = v, have_points = true;
    }
  }
  if (data_kind.empty()) throw bad("no DATA line");
  if (!have_fields) throw bad("no FIELDS line");
  // The most points PCL may size its buffer for: POINTS, or WIDTH x HEIGHT.
  std::uint64_t declared = have_points ? points : 0;
  if (have_width && width * height > declared) declared = width * height;
  if (declared > limits.max_points)
    throw fileError(path, "declares " + std::to_string(declared) + " points, more than the limit of " +
                              std::to_string(limits.max_points) +
                              " (raise it with --max-points or PCL_SMAC_MAX_POINTS)");
  std::uint64_t point_step = 0;
  for (std::size_t i = 0; i < fields; ++i) point_step += sizes[i] * counts[i];
  if (point_step > kMaxPointStep) throw bad("point records of " + std::to_string(point_step) + " bytes");
  const std::uint64_t need = declared * point_step;
  const std::uint64_t available = file_size > data_offset ? file_size - data_offset : 0;
  auto truncated = [&]() {
    return fileError(path, "PCD file is truncated: its header declares " + std::to_string(declared) +
                               " points of " + std::to_string(point_step) + " bytes, the file holds " +
                               std::to_string(available) + " bytes of data");
  };
  if (startsWith(data_kind, "binary_compressed")) {
    // Even for a header of no points PCL reads the stored sizes and allocates the
    // uncompressed one (found by fuzz/fuzz_read_pcd: 3.7 GB for a 200-byte file).
    std::uint32_t sizes_word[2] = {0, 0};
    in.clear();
    in.seekg(static_cast<std::streamoff>(data_offset));
    if (available < 8 || !in.read(reinterpret_cast<char*>(sizes_word), 8)) throw truncated();
    const std::uint64_t compressed = sizes_word[0], uncompressed = sizes_word[1];
    if (compressed > available - 8) throw truncated();
    if (uncompressed != need || uncompressed > kMaxCompressionRatio * compressed + 4096)
      throw fileError(path, "corrupt binary_compressed PCD: " + std::to_string(compressed) +
                                " compressed bytes claim " + std::to_string(uncompressed) +
                                " uncompressed, the header needs " + std::to_string(need));
  } else if (startsWith(data_kind, "binary")) {
    if (need > available) throw truncated();
  } else {
    // ascii: at least one character and one separator per value of at most 8 bytes.
    if (need > 4 * available + 4096) throw truncated();
  }
}

}  // namespace pcl_smac::detail
