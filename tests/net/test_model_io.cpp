// Model files: round trip, and a clear pcl_smac::Error for missing, truncated,
// other-architecture and other-class-count files.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/pipeline/semantic_backend.h"
#include "pcl_smac/net/net_backend.h"
#include "pcl_smac/net/model_io.h"
#include "test_support.h"

using namespace pcl_smac::net;

using pcl_smac_test::expectErrorContaining;

namespace {
std::string tempPath(const std::string& name) { return pcl_smac_test::processScratchFile(name); }

ModelInfo tinyInfo(int classes = 20) {
  ModelInfo info;
  info.config.base_width = 4;
  info.config.num_classes = classes;
  info.notes["purpose"] = "test";
  return info;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f << bytes;
}

// `bytes` without the header line that starts with `key` (the test fails if there is none).
std::string withoutHeaderLine(std::string bytes, const std::string& key) {
  const auto at = bytes.find(key);
  EXPECT_NE(at, std::string::npos) << key;
  if (at != std::string::npos) bytes.erase(at, bytes.find('\n', at) + 1 - at);
  return bytes;
}

}  // namespace

TEST(ModelIo, RoundTripGivesTheSameOutputs) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  net->eval();
  const std::string path = tempPath("roundtrip.smac");
  saveModel(path, net, info);
  LoadedModel m = readModel(path, 20);
  EXPECT_EQ(m.info.config.describe(), info.config.describe());
  EXPECT_EQ(m.info.notes.at("purpose"), "test");
  EXPECT_EQ(m.info.sensor.width, 2048);
  torch::NoGradGuard ng;
  const auto x = torch::randn({1, 6, 8, 16}).contiguous(at::MemoryFormat::ChannelsLast);
  const auto g = torch::randn({1, 5, 8, 16}).contiguous(at::MemoryFormat::ChannelsLast);
  EXPECT_TRUE(torch::equal(net->forward(x, g).logits, m.net->forward(x, g).logits));
}

TEST(ModelIo, MissingFile) {
  const std::string path = tempPath("does_not_exist.smac");
  expectErrorContaining([&] { readModel(path); }, path, "cannot open the model file");
  expectErrorContaining([&] { loadModel(path); }, path, "cannot open the model file");
}

TEST(ModelIo, NotAModelFile) {
  const std::string path = tempPath("garbage.smac");
  spit(path, "hello world\n");
  expectErrorContaining([&] { readModel(path); }, path, "not a pcl_smac model file");
  spit(path, "");
  expectErrorContaining([&] { readModel(path); }, path, "empty model file");
}

TEST(ModelIo, TruncatedFile) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  const std::string path = tempPath("full.smac");
  saveModel(path, net, info);
  const std::string bytes = slurp(path);
  const std::string cut = tempPath("truncated.smac");
  // Cut in the weights, in the header, and one byte short.
  for (const std::size_t keep : {bytes.size() - 1000, std::size_t{40}, bytes.size() - 1}) {
    spit(cut, bytes.substr(0, keep));
    expectErrorContaining([&] { readModel(cut); }, cut, "truncated model file");
  }
}

TEST(ModelIo, OtherClassCount) {
  const ModelInfo info = tinyInfo(7);
  SmacNet net(info.config);
  const std::string path = tempPath("seven.smac");
  saveModel(path, net, info);
  expectErrorContaining([&] { readModel(path, 20); }, path, "model predicts 7 classes, the class table has 20");
  // The backend loader checks against the bundled class table.
  expectErrorContaining([&] { loadModel(path); }, path, "7 classes");
}

TEST(ModelIo, OtherArchitecture) {
  // Weights of a width-4, one-CLSA-layer network under headers that say otherwise:
  // other shapes (width 8), missing tensors (two CLSA layers, deeper Cross blocks).
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  const std::string original = serializeModel(net, info);
  const std::string path = tempPath("otherarch.smac");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"base_width 4\n", "base_width 8\n"},
           {"clsa_layers 1\n", "clsa_layers 2\n"},
           {"cross_depth 1\n", "cross_depth 2\n"},
           {"clsa_hidden 8\n", "clsa_hidden 9\n"}}) {
    std::string bytes = original;
    const auto at = bytes.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    bytes.replace(at, from.size(), to);
    spit(path, bytes);
    expectErrorContaining([&] { readModel(path); }, path, "weights do not match the architecture");
  }
  // A header value that is not a number, and an unknown CLSA shape.
  std::string bad = original;
  bad.replace(bad.find("base_width 4\n"), 13, "base_width x\n");
  spit(path, bad);
  expectErrorContaining([&] { readModel(path); }, path, "bad value 'x' for 'base_width'");
  bad = original;
  bad.replace(bad.find("clsa_shape cross\n"), 17, "clsa_shape hexag\n");
  spit(path, bad);
  expectErrorContaining([&] { readModel(path); }, path, "unknown CLSA neighbourhood shape");
}

TEST(ModelIo, CorruptWeightsHeader) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  const std::string original = serializeModel(net, info);
  const auto at = original.find("weights_bytes ");
  ASSERT_NE(at, std::string::npos);
  const auto eol = original.find('\n', at);
  const std::string path = tempPath("corrupt.smac");
  // A negative size must not wrap around to a huge one (out-of-bounds read).
  for (const std::string value : {"-5", "0", "99999999999999999999"}) {
    std::string bytes = original;
    bytes.replace(at, eol - at, "weights_bytes " + value);
    spit(path, bytes);
    try {
      readModel(path);
      FAIL() << "weights_bytes " << value << " was accepted";
    } catch (const pcl_smac::Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
    }
  }
  // The header ends the file without a newline after "end".
  spit(path, original.substr(0, original.find("end\n") + 3));
  expectErrorContaining([&] { readModel(path); }, path, "truncated model file");
}

TEST(ModelIo, CorruptWeightsAreCaughtByTheChecksumBeforeLibTorchSeesThem) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  const std::string original = serializeModel(net, info);
  const std::string path = tempPath("bitflip.smac");
  // One flipped bit anywhere in the archive: its zip directory, a tensor's bytes, the end.
  const std::size_t weights_at = original.find("end\n") + 4;
  for (const std::size_t at : {weights_at + 10, (weights_at + original.size()) / 2, original.size() - 3}) {
    std::string bytes = original;
    bytes[at] = static_cast<char>(bytes[at] ^ 0x10);
    spit(path, bytes);
    expectErrorContaining([&] { readModel(path); }, path, "corrupt model file: the weights' CRC-32");
  }
  spit(path, withoutHeaderLine(original, "weights_crc32 "));
  expectErrorContaining([&] { readModel(path); }, path, "model header has no 'weights_crc32'");
}

namespace {
// A format-1 file is a format-2 file without the checksum line.
std::string formatOneOf(const std::string& v2) {
  std::string v1 = v2;
  v1.replace(0, v1.find('\n'), "pcl_smac-model 1");
  return withoutHeaderLine(v1, "weights_crc32 ");
}

// Exit status of scripts/upgrade_model_format.py IN OUT (its error messages silenced when `quiet`).
int runUpgradeScript(const std::string& in, const std::string& out, bool quiet = false) {
  const std::string script = std::string(PCL_SMAC_SOURCE_DIR) + "/scripts/upgrade_model_format.py";
  return std::system(("python3 '" + script + "' '" + in + "' '" + out + "'" + (quiet ? " 2>/dev/null" : "")).c_str());
}
}  // namespace

TEST(ModelIo, FormatOneIsRefusedAndTheUpgradeScriptConvertsIt) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  net->eval();
  const std::string v2 = serializeModel(net, info);
  const std::string v1 = formatOneOf(v2);
  const std::string old_path = tempPath("format1.smac"), new_path = tempPath("format2.smac");
  spit(old_path, v1);
  expectErrorContaining([&] { readModel(old_path); }, old_path, "upgrade_model_format.py");
  ASSERT_EQ(runUpgradeScript(old_path, new_path), 0);
  EXPECT_EQ(slurp(new_path), v2);  // the very bytes the library writes
  EXPECT_EQ(slurp(old_path), v1);  // input untouched
  // Converting a format-2 file, or onto the input, is refused.
  EXPECT_NE(runUpgradeScript(new_path, old_path + ".x", true), 0);
  EXPECT_NE(runUpgradeScript(old_path, old_path, true), 0);
  EXPECT_EQ(slurp(old_path), v1);
}

TEST(ModelIo, TheUpgradeScriptConvertsTheModelInsideACheckpoint) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  net->eval();
  const std::string v2 = serializeModel(net, info);
  const std::string v1 = formatOneOf(v2);
  // The trainer's checkpoint layout: header, the model file, the optimizer archive.
  const std::string optim = std::string("optimizer\0bytes", 15);
  const auto checkpoint = [&](const std::string& model) {
    return "pcl_smac-checkpoint 1\nstep 1200\nbest_pq 0.25\nmodel_bytes " + std::to_string(model.size()) +
           "\noptim_format momentum_by_index\noptim_bytes " + std::to_string(optim.size()) + "\nend\n" + model + optim;
  };
  const std::string old_path = tempPath("format1.ckpt"), new_path = tempPath("format2.ckpt");
  spit(old_path, checkpoint(v1));
  ASSERT_EQ(runUpgradeScript(old_path, new_path), 0);
  EXPECT_EQ(slurp(new_path), checkpoint(v2));  // model converted, sizes updated, the rest as it was
  EXPECT_EQ(slurp(old_path), checkpoint(v1));
  // A checkpoint cut inside its optimizer state is refused.
  const std::string cut = checkpoint(v1).substr(0, checkpoint(v1).size() - 4);
  spit(old_path, cut);
  EXPECT_NE(runUpgradeScript(old_path, new_path + ".x", true), 0);
  EXPECT_FALSE(std::filesystem::exists(new_path + ".x"));
}

TEST(ModelIo, NonFiniteWeights) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  {
    torch::NoGradGuard ng;
    net->named_parameters()["sem_head.weight"].view(-1)[3] = std::numeric_limits<float>::quiet_NaN();
  }
  const std::string path = tempPath("nan.smac");
  saveModel(path, net, info);
  expectErrorContaining([&] { readModel(path); }, path, "model weights are not finite (tensor 'sem_head.weight')");
}

TEST(ModelIo, RegisteredLoaderIsUsedByTheCore) {
  registerBackend();
  const ModelInfo info = tinyInfo(pcl_smac::ClassConfig::loadDefault().numClasses());
  SmacNet net(info.config);
  const std::string path = tempPath("registered.smac");
  saveModel(path, net, info);
  const auto backend = pcl_smac::loadSemanticBackend(path);
  ASSERT_TRUE(backend);
  EXPECT_TRUE(backend->hasSmaHead());
  EXPECT_EQ(backend->sensor().height, 64);
  EXPECT_NE(backend->name().find(path), std::string::npos);
}

TEST(ModelIo, HeaderSizesThatWouldWrapOrRunPastTheEndAreErrors) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  std::string bytes = serializeModel(net, info);
  const auto at = bytes.find("weights_bytes ");
  ASSERT_NE(at, std::string::npos);
  const auto eol = bytes.find('\n', at);
  // 2^64 - 1: offset + size would wrap around to a small number.
  std::string huge = bytes;
  huge.replace(at, eol - at, "weights_bytes 18446744073709551615");
  expectErrorContaining([&] { parseModel(huge, "huge.smac"); }, "huge.smac", "weights_bytes");
  // "end" as the very last bytes (no newline, no weights).
  const std::string header_only = bytes.substr(0, bytes.find("end\n") + 3);
  expectErrorContaining([&] { parseModel(header_only, "bare.smac"); }, "bare.smac", "truncated model file");
  // Absurd hidden widths are refused before any network is built.
  std::string wide = bytes;
  const auto h = wide.find("sma_hidden ");
  wide.replace(h, wide.find('\n', h) - h, "sma_hidden 100000000");
  expectErrorContaining([&] { parseModel(wide, "wide.smac"); }, "wide.smac", "hidden widths must be in [1, 1024]");
}

TEST(NetBackendBatch, OneForwardPassGivesThePerImageResults) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  NetBackend backend(LoadedModel{net, info}, "tiny");
  backend.setNumberOfThreads(1);
  std::vector<pcl_smac::RangeImage> images(3);
  for (std::size_t k = 0; k < images.size(); ++k) {
    auto& im = images[k];
    im.height = 8;
    im.width = 32;
    const std::size_t n = 8 * 32;
    im.input.resize(n * pcl_smac::RangeImage::kInputChannels);
    for (std::size_t i = 0; i < im.input.size(); ++i) im.input[i] = std::sin(0.37 * i + k);
    im.range.assign(n, 5.0f);
    im.xyz.resize(n * 3);
    for (std::size_t i = 0; i < im.xyz.size(); ++i) im.xyz[i] = std::cos(0.11 * i * (k + 1));
    im.remission.assign(n, 0.5f);
    im.pixel_point.resize(n);
    for (std::size_t i = 0; i < n; ++i) im.pixel_point[i] = (i + k) % 3 ? static_cast<int>(i) : -1;
  }
  const auto batch = backend.predictBatch({&images[0], &images[1], &images[2]});
  ASSERT_EQ(batch.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto one = backend.predict(images[k]);
    EXPECT_EQ(batch[k].semantic, one.semantic) << k;
    ASSERT_EQ(batch[k].offset_xy.size(), one.offset_xy.size());
    for (std::size_t i = 0; i < one.offset_xy.size(); ++i) EXPECT_NEAR(batch[k].offset_xy[i], one.offset_xy[i], 1e-4);
    for (std::size_t i = 0; i < one.features.size(); ++i) EXPECT_NEAR(batch[k].features[i], one.features[i], 1e-4);
  }
  images[1].width = 16;
  expectErrorContaining([&] { backend.predictBatch({&images[0], &images[1]}); }, "NetBackend::predictBatch", "images of different sizes");
}

TEST(NetBackendBatch, MemoryEstimateIsMeasuredAndLinear) {
  const ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  NetBackend backend(LoadedModel{net, info}, "tiny");
  backend.setNumberOfThreads(1);
  const std::size_t one = backend.estimateBatchBytes(1, 16, 256);
  // At least the logits the network returns for a 16 x 256 image (20 classes, float).
  EXPECT_GE(one, 16u * 256u * 20u * 4u);
  EXPECT_EQ(backend.estimateBatchBytes(4, 16, 256), 4 * one);
  // Twice the width, about twice the memory (measured at min(width, 128) columns).
  EXPECT_EQ(backend.estimateBatchBytes(1, 16, 512), 2 * one);
  EXPECT_EQ(backend.estimateBatchBytes(0, 16, 256), 0u);
  // A wider network needs more.
  ModelInfo wide = tinyInfo();
  wide.config.base_width = 16;
  SmacNet wide_net(wide.config);
  NetBackend wide_backend(LoadedModel{wide_net, wide}, "wide");
  EXPECT_GT(wide_backend.estimateBatchBytes(1, 16, 256), one);
}

// The remission input: absent from the header for a per-pixel model (files as before),
// "scan-mean" and "both" round-trip, and any other value is refused naming the file.
TEST(ModelIo, RemissionInputRoundTripsAndBadValuesAreRefused) {
  ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  const std::string per_pixel = serializeModel(net, info);
  EXPECT_EQ(per_pixel.find("remission_input"), std::string::npos);
  EXPECT_EQ(parseModel(per_pixel, "a.smac").info.remission_input, ModelInfo::RemissionInput::kPerPixel);
  info.remission_input = ModelInfo::RemissionInput::kScanMean;
  const std::string scan_mean = serializeModel(net, info);
  EXPECT_NE(scan_mean.find("remission_input scan-mean\n"), std::string::npos);
  EXPECT_EQ(parseModel(scan_mean, "b.smac").info.remission_input, ModelInfo::RemissionInput::kScanMean);
  std::string explicit_per_pixel = scan_mean;
  explicit_per_pixel.replace(explicit_per_pixel.find("scan-mean"), 9, "per-pixel");
  EXPECT_EQ(parseModel(explicit_per_pixel, "c.smac").info.remission_input, ModelInfo::RemissionInput::kPerPixel);
  info.remission_input = ModelInfo::RemissionInput::kBoth;
  const std::string both = serializeModel(net, info);
  EXPECT_NE(both.find("remission_input both\n"), std::string::npos);
  EXPECT_EQ(parseModel(both, "e.smac").info.remission_input, ModelInfo::RemissionInput::kBoth);
  std::string bad = scan_mean;
  bad.replace(bad.find("scan-mean"), 9, "scan-max!");
  expectErrorContaining([&] { parseModel(bad, "d.smac"); }, "d.smac", "remission_input");
}

// The BatchNorm statistics: absent from the header for running statistics (files as before),
// "scan" round-trips, and any other value is refused naming the file.
TEST(ModelIo, BatchNormStatisticsRoundTripAndBadValuesAreRefused) {
  ModelInfo info = tinyInfo();
  SmacNet net(info.config);
  const std::string running = serializeModel(net, info);
  EXPECT_EQ(running.find("batch_norm_statistics"), std::string::npos);
  EXPECT_EQ(parseModel(running, "a.smac").info.batch_norm_statistics, ModelInfo::BatchNormStatistics::kRunning);
  info.batch_norm_statistics = ModelInfo::BatchNormStatistics::kScan;
  const std::string scan = serializeModel(net, info);
  EXPECT_NE(scan.find("batch_norm_statistics scan\n"), std::string::npos);
  EXPECT_EQ(parseModel(scan, "b.smac").info.batch_norm_statistics, ModelInfo::BatchNormStatistics::kScan);
  std::string bad = scan;
  bad.replace(bad.find("statistics scan"), 15, "statistics both");
  expectErrorContaining([&] { parseModel(bad, "d.smac"); }, "d.smac", "batch_norm_statistics");
}
