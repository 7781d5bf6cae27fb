#include "pcl_smac/net/model_io.h"

#include <cmath>
#include <sstream>
#include <type_traits>

#include <boost/crc.hpp>

#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/read_file.h"
#include "header_fields.h"
#include "sensor_header_fields.h"

namespace pcl_smac::net {
namespace {
const char* const kMagic = "pcl_smac-model";

/// The standard CRC-32 (as zlib and Python's zlib.crc32 compute it).
std::uint32_t crc32Of(const char* data, std::size_t size) {
  boost::crc_32_type crc;
  crc.process_bytes(data, size);
  return crc.checksum();
}

std::string joinDoubles(const double* v, std::size_t n) {
  std::ostringstream s;
  s.precision(9);
  for (std::size_t i = 0; i < n; ++i) s << (i ? "," : "") << v[i];
  return s.str();
}

/// `text` as one number and nothing else; unsigned types refuse a sign (which istream would
/// wrap around), floating-point ones refuse values that are not finite.
template <typename T>
T parseValue(const std::string& text, const std::string& key, const std::string& source) {
  std::istringstream s(text);
  T v{};
  const bool ok = !(std::is_unsigned_v<T> && text.find('-') != std::string::npos) && (s >> v) &&
                  (s >> std::ws).eof();
  if (!ok) throw fileError(source, "model header: bad value '" + text + "' for '" + key + "'");
  if constexpr (std::is_floating_point_v<T>)
    if (!std::isfinite(v)) throw fileError(source, "model header: '" + key + "' is not finite");
  return v;
}

template <typename T>
T parseNumber(const std::map<std::string, std::string>& kv, const std::string& key, const std::string& source) {
  const auto it = kv.find(key);
  if (it == kv.end()) throw fileError(source, "model header has no '" + key + "'");
  return parseValue<T>(it->second, key, source);
}

std::vector<float> parseFloats(const std::map<std::string, std::string>& kv, std::size_t n, const std::string& key,
                               const std::string& source) {
  const auto it = kv.find(key);
  if (it == kv.end()) throw fileError(source, "model header has no '" + key + "'");
  std::vector<float> v;
  std::stringstream s(it->second);
  std::string item;
  while (std::getline(s, item, ',')) v.push_back(parseValue<float>(item, key, source));
  if (v.size() != n) throw fileError(source, "model header: '" + key + "' needs " + std::to_string(n) + " values");
  return v;
}

/// An optional header field spelled as one word of an enumeration: `value` is left as it is
/// when the field is absent; a word `parse` refuses is an error naming the file and the field.
template <typename T>
void readWordField(const std::map<std::string, std::string>& kv, const std::string& key,
                   T (*parse)(const std::string&), const std::string& source, T& value) {
  const auto it = kv.find(key);
  if (it == kv.end()) return;
  try {
    value = parse(it->second);
  } catch (const Error& e) {
    throw fileError(source, "header field '" + key + "': " + e.what());
  }
}

/// Throws when `value` is not positive (the header's scales, sizes and radii).
void requirePositive(double value, const std::string& key, const std::string& source) {
  if (!(value > 0)) throw fileError(source, "model header: '" + key + "' must be positive");
}
}  // namespace

std::string toString(ModelInfo::RemissionInput input) {
  switch (input) {
    case ModelInfo::RemissionInput::kPerPixel: return "per-pixel";
    case ModelInfo::RemissionInput::kScanMean: return "scan-mean";
    case ModelInfo::RemissionInput::kBoth: return "both";
  }
  throw Error("unknown RemissionInput");
}

ModelInfo::RemissionInput parseRemissionInput(const std::string& word) {
  for (const auto input : {ModelInfo::RemissionInput::kPerPixel, ModelInfo::RemissionInput::kScanMean,
                           ModelInfo::RemissionInput::kBoth})
    if (word == toString(input)) return input;
  throw Error("a remission input is 'per-pixel', 'scan-mean' or 'both', not '" + word + "'");
}

std::string toString(ModelInfo::BatchNormStatistics statistics) {
  switch (statistics) {
    case ModelInfo::BatchNormStatistics::kRunning: return "running";
    case ModelInfo::BatchNormStatistics::kScan: return "scan";
  }
  throw Error("unknown BatchNormStatistics");
}

ModelInfo::BatchNormStatistics parseBatchNormStatistics(const std::string& word) {
  for (const auto s : {ModelInfo::BatchNormStatistics::kRunning, ModelInfo::BatchNormStatistics::kScan})
    if (word == toString(s)) return s;
  throw Error("BatchNorm statistics are 'running' or 'scan', not '" + word + "'");
}

std::string serializeModel(SmacNet& net, const ModelInfo& info) {
  const NetConfig& c = info.config;
  std::ostringstream h;
  h.precision(9);
  h << kMagic << " " << kModelFormatVersion << "\n";
  h << "num_classes " << c.num_classes << "\n";
  h << "base_width " << c.base_width << "\n";
  h << "cross_depth " << c.cross_depth << "\n";
  h << "clsa_layers " << c.clsa_layers << "\n";
  h << "clsa_kernel " << c.clsa_kernel << "\n";
  h << "clsa_shape " << toString(c.clsa_shape) << "\n";
  h << "clsa_hidden " << c.clsa_hidden << "\n";
  h << "sma_hidden " << c.sma_hidden << "\n";
  detail::writeSensorFields(h, info.sensor);
  double mean[5], stdv[5];
  for (int i = 0; i < 5; ++i) mean[i] = info.normalization.mean[i], stdv[i] = info.normalization.std[i];
  h << "norm_mean " << joinDoubles(mean, 5) << "\n";
  h << "norm_std " << joinDoubles(stdv, 5) << "\n";
  h << "sma_cell_size " << info.sma.cell_size << "\n";
  h << "sma_kernel " << info.sma.kernel_size << "\n";
  h << "bfs_radius " << info.bfs_radius << "\n";
  if (info.remission_input != ModelInfo::RemissionInput::kPerPixel)
    h << "remission_input " << toString(info.remission_input) << "\n";
  if (info.batch_norm_statistics != ModelInfo::BatchNormStatistics::kRunning)
    h << "batch_norm_statistics " << toString(info.batch_norm_statistics) << "\n";
  for (const auto& [k, v] : info.notes) {
    std::string clean = v;
    for (auto& ch : clean)
      if (ch == '\n') ch = ' ';
    h << "note_" << k << " " << clean << "\n";
  }
  torch::serialize::OutputArchive archive;
  if (net->parameters().front().scalar_type() == torch::kFloat)
    net->save(archive);
  else
    copyOfNetwork(net, c)->save(archive);
  std::ostringstream body;
  archive.save_to(body);
  const std::string weights = body.str();
  h << "weights_bytes " << weights.size() << "\n";
  h << "weights_crc32 " << crc32Of(weights.data(), weights.size()) << "\n";
  h << "end\n";
  return h.str() + weights;
}

void saveModel(const std::string& path, SmacNet& net, const ModelInfo& info) {
  const std::string bytes = serializeModel(net, info);
  writeFileAtomic(path, bytes.data(), bytes.size());
}

LoadedModel parseModel(const std::string& bytes, const std::string& source, int expected_classes) {
  std::istringstream in(bytes);
  std::string line;
  if (!std::getline(in, line) || line.rfind(kMagic, 0) != 0)
    throw fileError(source, "not a pcl_smac model file (no '" + std::string(kMagic) + "' header)");
  int version = 0;
  {
    std::istringstream s(line.substr(std::string(kMagic).size()));
    s >> version;
  }
  if (version == 1)
    throw fileError(source, "model format version 1 (no weights checksum), this library reads " +
                                std::to_string(kModelFormatVersion) +
                                "; convert it with scripts/upgrade_model_format.py");
  if (version != kModelFormatVersion)
    throw fileError(source, "model format version " + std::to_string(version) + ", this library reads " +
                                std::to_string(kModelFormatVersion));
  std::map<std::string, std::string> kv;
  if (!detail::readHeaderFields(in, kv, source))
    throw fileError(source, "truncated model file (header not terminated)");
  LoadedModel m;
  ModelInfo& info = m.info;
  NetConfig& c = info.config;
  try {
    c.num_classes = parseNumber<int>(kv, "num_classes", source);
    c.base_width = parseNumber<int>(kv, "base_width", source);
    c.cross_depth = parseNumber<int>(kv, "cross_depth", source);
    c.clsa_layers = parseNumber<int>(kv, "clsa_layers", source);
    c.clsa_kernel = parseNumber<int>(kv, "clsa_kernel", source);
    c.clsa_shape = parseNeighbourhoodShape(kv["clsa_shape"]);
    c.clsa_hidden = parseNumber<int>(kv, "clsa_hidden", source);
    c.sma_hidden = parseNumber<int>(kv, "sma_hidden", source);
    c.validate();
    info.sensor = detail::readSensorFields(kv, source);
    const auto mean = parseFloats(kv, 5, "norm_mean", source);
    const auto stdv = parseFloats(kv, 5, "norm_std", source);
    for (int i = 0; i < 5; ++i) {
      requirePositive(stdv[i], "norm_std", source);
      info.normalization.mean[i] = mean[i], info.normalization.std[i] = stdv[i];
    }
    info.sma.cell_size = parseNumber<double>(kv, "sma_cell_size", source);
    requirePositive(info.sma.cell_size, "sma_cell_size", source);
    info.sma.kernel_size = parseNumber<int>(kv, "sma_kernel", source);
    requirePositive(info.sma.kernel_size, "sma_kernel", source);
    info.bfs_radius = parseNumber<double>(kv, "bfs_radius", source);
    requirePositive(info.bfs_radius, "bfs_radius", source);
    readWordField(kv, "remission_input", &parseRemissionInput, source, info.remission_input);
    readWordField(kv, "batch_norm_statistics", &parseBatchNormStatistics, source, info.batch_norm_statistics);
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(source, 0) == 0) throw;
    throw fileError(source, what);
  } catch (const std::exception& e) {
    throw fileError(source, std::string("malformed model header: ") + e.what());
  }
  for (const auto& [k, v] : kv)
    if (k.rfind("note_", 0) == 0) info.notes[k.substr(5)] = v;
  if (expected_classes > 0 && c.num_classes != expected_classes)
    throw fileError(source, "model predicts " + std::to_string(c.num_classes) + " classes, the class table has " +
                                std::to_string(expected_classes));
  // A signed parse: "-5" must not wrap around to a huge size_t.
  const auto weights_bytes = parseNumber<long long>(kv, "weights_bytes", source);
  if (weights_bytes <= 0) throw fileError(source, "model header: weights_bytes must be positive");
  const auto stored_crc = parseNumber<unsigned long long>(kv, "weights_crc32", source);
  const std::streamoff pos = in.tellg();  // -1 when the header ends the file without a newline
  const std::size_t offset = pos < 0 ? bytes.size() : static_cast<std::size_t>(pos);
  if (static_cast<unsigned long long>(weights_bytes) > bytes.size() - offset)
    throw fileError(source, "truncated model file (" + std::to_string(bytes.size() - offset) + " of " +
                                std::to_string(weights_bytes) + " weight bytes)");
  // LibTorch's archive reader is not hardened against corrupt input: it only gets bytes
  // whose checksum the writer stored.
  const std::uint32_t crc = crc32Of(bytes.data() + offset, static_cast<std::size_t>(weights_bytes));
  if (stored_crc != crc)
    throw fileError(source, "corrupt model file: the weights' CRC-32 is " + std::to_string(crc) +
                                ", the header says " + std::to_string(stored_crc));
  m.net = SmacNet(c);
  std::map<std::string, std::pair<std::vector<int64_t>, c10::ScalarType>> shapes;
  for (const auto& p : m.net->named_parameters()) shapes[p.key()] = {p.value().sizes().vec(), p.value().scalar_type()};
  for (const auto& b : m.net->named_buffers()) shapes[b.key()] = {b.value().sizes().vec(), b.value().scalar_type()};
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(bytes.data() + offset, static_cast<std::size_t>(weights_bytes));
    m.net->load(archive);
  } catch (const c10::Error& e) {
    std::string msg = e.what_without_backtrace();
    if (msg.size() > 300) msg = msg.substr(0, 300) + "...";
    throw fileError(source, "weights do not match the architecture in the header (" + c.describe() + "): " + msg);
  } catch (const std::exception& e) {
    // LibTorch's archive reader reports some corruptions with other exception types.
    std::string msg = e.what();
    if (msg.size() > 300) msg = msg.substr(0, 300) + "...";
    throw fileError(source, "unreadable weights archive: " + msg);
  }
  // load() replaces tensors by name without checking shapes or types: check them here.
  const auto check = [&](const std::string& key, const torch::Tensor& t) {
    if (t.sizes().vec() != shapes[key].first)
      throw fileError(source, "weights do not match the architecture in the header (" + c.describe() +
                                  "): tensor '" + key + "' has another shape");
    if (t.scalar_type() != shapes[key].second || t.layout() != torch::kStrided || !t.device().is_cpu())
      throw fileError(source, "weights do not match the architecture in the header (" + c.describe() +
                                  "): tensor '" + key + "' has another type");
  };
  for (const auto& p : m.net->named_parameters()) check(p.key(), p.value());
  for (const auto& b : m.net->named_buffers()) check(b.key(), b.value());
  // A diverged training run saves NaN weights; such a model would label every point 0.
  for (const auto& p : m.net->named_parameters())
    if (!torch::isfinite(p.value()).all().item<bool>())
      throw fileError(source, "model weights are not finite (tensor '" + p.key() + "')");
  for (const auto& b : m.net->named_buffers())
    if (b.value().is_floating_point() && !torch::isfinite(b.value()).all().item<bool>())
      throw fileError(source, "model weights are not finite (buffer '" + b.key() + "')");
  m.net->eval();
  return m;
}

LoadedModel readModel(const std::string& path, int expected_classes) {
  const std::string bytes = readWholeFile(path, "model file");
  if (bytes.empty()) throw fileError(path, "empty model file");
  return parseModel(bytes, path, expected_classes);
}

void copyWeights(SmacNet& from, SmacNet& to) {
  torch::NoGradGuard no_grad;
  auto src = from->named_parameters();
  for (auto& p : to->named_parameters()) p.value().copy_(src[p.key()]);
  auto srcb = from->named_buffers();
  for (auto& b : to->named_buffers()) b.value().copy_(srcb[b.key()]);
}

SmacNet copyOfNetwork(SmacNet& from, const NetConfig& config, torch::ScalarType dtype) {
  auto generator = at::detail::getDefaultCPUGenerator();
  const at::Tensor state = generator.get_state();
  SmacNet copy(config);
  generator.set_state(state);
  if (dtype != torch::kFloat) copy->to(dtype);
  copyWeights(from, copy);
  copy->eval();
  return copy;
}

PanopticParams pipelineParams(const ModelInfo& info) {
  PanopticParams params;
  params.instance.sma = info.sma;
  params.instance.bfs_radius = static_cast<float>(info.bfs_radius);
  return params;
}

}  // namespace pcl_smac::net
