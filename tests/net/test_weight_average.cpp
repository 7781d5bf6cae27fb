// Weight averages of model files: every parameter and float buffer is the mean of the files',
// the notes name them, and models whose weights do not mean the same thing (another
// architecture, another sensor) are refused naming the file.
#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/net/weight_average.h"
#include "test_support.h"
#include "tiny_model.h"

using namespace pcl_smac;
using namespace pcl_smac::net;

namespace {
// A tiny model whose parameters and BatchNorm running statistics all differ from another
// seed's (BatchNorm's fresh scales and statistics are the same in every model), saved to `path`.
void saveTiny(const std::string& path, std::uint64_t seed, int width = 128, int base_width = 4) {
  LoadedModel m = pcl_smac_test::tinyModel(ModelInfo::RemissionInput::kPerPixel, seed);
  if (base_width != m.info.config.base_width) {
    m.info.config.base_width = base_width;
    torch::manual_seed(seed);
    m.net = SmacNet(m.info.config);
  }
  m.info.sensor.width = width;
  torch::NoGradGuard no_grad;
  torch::manual_seed(seed + 100);
  for (auto& p : m.net->named_parameters()) p.value().add_(torch::rand_like(p.value()) * 0.1);
  for (auto& b : m.net->named_buffers())
    if (b.value().is_floating_point()) b.value().copy_(torch::rand_like(b.value()) + 0.5);
  saveModel(path, m.net, m.info);
}

void expectRefused(const std::vector<std::string>& paths, const std::string& file, const std::string& why) {
  try {
    averageModels(paths);
    ADD_FAILURE() << "averaging " << file << " was not refused";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(why), std::string::npos) << what;
  }
}
}  // namespace

TEST(WeightAverage, ParametersAndBuffersAreTheMeansOfTheFiles) {
  const pcl_smac_test::ScratchDir dir;
  const std::string a = dir.file("a.smac"), b = dir.file("b.smac"), c = dir.file("c.smac");
  saveTiny(a, 3);
  saveTiny(b, 5);
  saveTiny(c, 9);
  const LoadedModel ma = readModel(a), mb = readModel(b), mc = readModel(c);
  const LoadedModel avg = averageModels({a, b, c});
  const auto pa = ma.net->named_parameters(), pb = mb.net->named_parameters(), pc = mc.net->named_parameters();
  std::size_t checked = 0;
  for (const auto& p : avg.net->named_parameters()) {
    const torch::Tensor mean = (pa[p.key()] + pb[p.key()] + pc[p.key()]) / 3.0;
    ASSERT_TRUE(torch::allclose(p.value(), mean, 1e-6, 1e-6)) << p.key();
    ASSERT_FALSE(torch::allclose(pa[p.key()], pb[p.key()])) << p.key() << " is the same in both inputs";
    ++checked;
  }
  EXPECT_GT(checked, 10u);
  const auto ba = ma.net->named_buffers(), bb = mb.net->named_buffers(), bc = mc.net->named_buffers();
  std::size_t statistics = 0;
  for (const auto& x : avg.net->named_buffers()) {
    if (!x.value().is_floating_point()) continue;
    ASSERT_TRUE(torch::allclose(x.value(), (ba[x.key()] + bb[x.key()] + bc[x.key()]) / 3.0, 1e-6, 1e-6)) << x.key();
    ++statistics;
  }
  EXPECT_GT(statistics, 0u);
  EXPECT_EQ(avg.info.notes.at("averaged_from"), a + ", " + b + ", " + c);
  // Written and read back, the average is a model file like any other.
  const std::string out = dir.file("avg.smac");
  LoadedModel written = averageModels({a, a});
  saveModel(out, written.net, written.info);
  const auto same = readModel(out).net->named_parameters();
  for (const auto& p : pa) ASSERT_TRUE(torch::allclose(same[p.key()], p.value(), 1e-6, 1e-6)) << p.key();
}

TEST(WeightAverage, ModelsOfAnotherArchitectureOrSensorAreRefusedByName) {
  const pcl_smac_test::ScratchDir dir;
  const std::string a = dir.file("a.smac"), wide = dir.file("wide_net.smac"), sensor = dir.file("other_sensor.smac");
  saveTiny(a, 3);
  saveTiny(wide, 3, 128, 8);
  saveTiny(sensor, 3, 256);
  expectRefused({a, wide}, wide, "architecture");
  expectRefused({a, sensor}, sensor, "sensor");
  expectRefused({a, dir.file("missing.smac")}, "missing.smac", "missing.smac");
  EXPECT_THROW(averageModels({}), Error);
}
