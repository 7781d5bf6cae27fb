// Training smoke tests on tiny images: the loss goes down, and --resume continues exactly.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/net/trainer.h"
#include "test_support.h"

using namespace pcl_smac;
using namespace pcl_smac::net;

namespace {
const std::string kSample = std::string(PCL_SMAC_SOURCE_DIR) + "/data/samples/sim_hdl64";

LabeledScan sampleScan() {
  LabeledScan s;
  readBin(kSample + ".bin", s.cloud);
  s.labels = readLabels(kSample + ".label", static_cast<long long>(s.cloud.size()));
  return s;
}

// A 16 x 256 image of the sample scan (a coarse HDL-64E), no augmentation, full image:
// every step sees the same batch, so the loss must fall.
TrainOptions tinyOptions(const std::string& dir) {
  TrainOptions o;
  o.net.base_width = 4;
  o.sensor = SensorParams::hdl64();
  o.sensor.height = 16;
  o.sensor.width = 256;
  o.crop_width = 0;
  o.batch = 1;
  o.augment = AugmentParams{false, false, 1.0, 1.0, 0.0};
  o.lr = 0.05;
  o.warmup_steps = 0;
  o.final_lr_ratio = 1.0;
  o.threads = 2;
  o.log_every = 1;
  o.checkpoint_every = 1000;
  o.validate_every = 0;
  o.out_dir = dir;
  return o;
}

// Four steps of tinyOptions with the weight average from step 1.
TrainOptions averagedOptions(const std::string& dir) {
  TrainOptions o = tinyOptions(dir);
  o.steps = 4;
  o.ema_decay = 0.5;
  o.ema_start = 1;
  return o;
}

std::string freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("pcl_smac_train_" + name + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}
// A run of `o` "interrupted" after `stop_at` steps (its checkpoint written), then a new
// trainer resumed from that checkpoint, not yet run on.
std::unique_ptr<Trainer> interruptedAndResumed(const TrainOptions& o, const ClassConfig& classes,
                                               const ScanSource& source, int stop_at) {
  {
    Trainer first(o, classes, source, {});
    first.run({}, stop_at);
    EXPECT_EQ(first.step(), stop_at);
  }
  auto second = std::make_unique<Trainer>(o, classes, source, std::vector<LabeledScan>{});
  EXPECT_TRUE(second->resume());
  EXPECT_EQ(second->step(), stop_at);
  return second;
}
}  // namespace

TEST(Training, LossGoesDownOnTinyImages) {
  if (!std::filesystem::exists(kSample + ".bin")) GTEST_SKIP() << "no " << kSample << ".bin";
  const LabeledScan scan = sampleScan();
  TrainOptions o = tinyOptions(freshDir("smoke"));
  o.steps = 25;
  Trainer trainer(o, ClassConfig::loadDefault(), [&](std::uint64_t) { return scan; }, {});
  std::vector<double> loss;
  TrainCallbacks cb;
  cb.on_step = [&](int, const LossRow& r) { loss.push_back(r.total); };
  trainer.run(cb);
  ASSERT_EQ(loss.size(), 25u);
  for (double l : loss) ASSERT_TRUE(std::isfinite(l));
  const double first = (loss[0] + loss[1] + loss[2]) / 3, last = (loss[22] + loss[23] + loss[24]) / 3;
  EXPECT_LT(last, 0.8 * first) << "first " << first << " last " << last;
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/final.smac"));
  EXPECT_EQ(trainer.csvRows().size(), 25u);
}

TEST(Training, ResumeContinuesExactly) {
  if (!std::filesystem::exists(kSample + ".bin")) GTEST_SKIP() << "no " << kSample << ".bin";
  const LabeledScan scan = sampleScan();
  const auto source = [&](std::uint64_t) { return scan; };
  const ClassConfig classes = ClassConfig::loadDefault();
  TrainOptions a = tinyOptions(freshDir("straight"));
  a.steps = 4;
  a.augment = AugmentParams();  // augmentation and crops on: they must replay too
  a.crop_width = 128;
  Trainer straight(a, classes, source, {});
  straight.run();

  TrainOptions b = a;
  b.out_dir = freshDir("resumed");
  const auto resumed = interruptedAndResumed(b, classes, source, 2);
  Trainer& second = *resumed;
  second.run();
  auto pa = straight.network()->named_parameters();
  for (const auto& p : second.network()->named_parameters())
    EXPECT_TRUE(torch::equal(p.value(), pa[p.key()])) << p.key();
  auto ba = straight.network()->named_buffers();
  for (const auto& p : second.network()->named_buffers())
    EXPECT_TRUE(torch::equal(p.value(), ba[p.key()])) << p.key();
  // The CSV log has the same loss values (wall time aside) for the same steps.
  const auto losses = [](const std::string& row) {
    std::size_t at = 0;
    for (int k = 0; k < 9; ++k) at = row.find(',', at) + 1;
    return row.substr(0, at);
  };
  ASSERT_EQ(second.csvRows().size(), 4u);
  ASSERT_EQ(straight.csvRows().size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(losses(second.csvRows()[i]), losses(straight.csvRows()[i]));
}

// A checkpoint or log whose numbers are not numbers is a pcl_smac::Error naming the file,
// not a std::invalid_argument or std::out_of_range from the standard library.
TEST(Training, MalformedCheckpointNumbersAreErrorsNamingTheFile) {
  if (!std::filesystem::exists(kSample + ".bin")) GTEST_SKIP() << "no " << kSample << ".bin";
  const LabeledScan scan = sampleScan();
  const auto source = [&](std::uint64_t) { return scan; };
  const ClassConfig classes = ClassConfig::loadDefault();
  TrainOptions o = tinyOptions(freshDir("malformed"));
  o.steps = 2;
  interruptedAndResumed(o, classes, source, 1);
  const std::string ckpt = o.out_dir + "/checkpoint.ckpt", log = o.out_dir + "/log.csv";
  const auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const auto spit = [](const std::string& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
  };
  const std::string good_ckpt = slurp(ckpt), good_log = slurp(log);
  const auto resumeError = [&]() {
    return pcl_smac_test::errorOf([&] { Trainer(o, classes, source, {}).resume(); });
  };
  for (const std::string bad : {"12x", "", "-5", "99999999999999999999999"}) {
    std::string edited = good_ckpt;
    const auto at = edited.find("model_bytes ") + 12;
    edited.replace(at, edited.find('\n', at) - at, bad);
    spit(ckpt, edited);
    const std::string e = resumeError();
    EXPECT_NE(e.find(ckpt), std::string::npos) << "model_bytes '" << bad << "': " << e;
    EXPECT_NE(e.find("model_bytes"), std::string::npos) << e;
  }
  spit(ckpt, good_ckpt);
  spit(log, good_log + "x,1,2\n");
  const std::string e = resumeError();
  EXPECT_NE(e.find(log), std::string::npos) << e;
  spit(log, good_log);
  EXPECT_EQ(resumeError(), "");
}

// The moving average of the weights: a copy at ema_start, then ema = d ema + (1 - d) w
// after every step, parameters and BatchNorm statistics alike.
TEST(Training, WeightAverageFollowsTheDecay) {
  if (!std::filesystem::exists(kSample + ".bin")) GTEST_SKIP() << "no " << kSample << ".bin";
  const LabeledScan scan = sampleScan();
  TrainOptions o = tinyOptions(freshDir("ema"));
  o.steps = 4;
  o.ema_decay = 0.75;
  o.ema_start = 2;
  Trainer trainer(o, ClassConfig::loadDefault(), [&](std::uint64_t) { return scan; }, {});
  const auto weights = [&] {
    std::map<std::string, torch::Tensor> w;
    for (const auto& p : trainer.network()->named_parameters()) w[p.key()] = p.value().detach().clone();
    for (const auto& b : trainer.network()->named_buffers())
      if (b.value().is_floating_point()) w[b.key()] = b.value().clone();
    return w;
  };
  trainer.trainStep(0);
  EXPECT_FALSE(trainer.averagedNetwork()) << "the average starts at step 2";
  trainer.trainStep(1);
  ASSERT_TRUE(trainer.averagedNetwork());
  std::map<std::string, torch::Tensor> expected = weights();  // a copy at step 2
  for (int step = 2; step < 4; ++step) {
    trainer.trainStep(step);
    for (auto& [name, avg] : expected) avg = 0.75 * avg + 0.25 * weights().at(name);
  }
  std::map<std::string, torch::Tensor> got;
  for (const auto& p : trainer.averagedNetwork()->named_parameters()) got[p.key()] = p.value();
  for (const auto& b : trainer.averagedNetwork()->named_buffers()) got[b.key()] = b.value();
  std::size_t moved = 0;
  for (const auto& [name, avg] : expected) {
    ASSERT_TRUE(got.count(name)) << name;
    EXPECT_TRUE(torch::allclose(got[name], avg, 1e-5, 1e-6)) << name;
    if (!torch::allclose(avg, weights().at(name), 1e-5, 1e-6)) ++moved;
  }
  EXPECT_GT(moved, expected.size() / 2) << "the average must differ from the last weights";
}

// A run interrupted and resumed keeps the average in its checkpoint: the same average and
// the same final_ema.smac as the uninterrupted run.
TEST(Training, WeightAverageResumesExactly) {
  if (!std::filesystem::exists(kSample + ".bin")) GTEST_SKIP() << "no " << kSample << ".bin";
  const LabeledScan scan = sampleScan();
  const auto source = [&](std::uint64_t) { return scan; };
  const ClassConfig classes = ClassConfig::loadDefault();
  TrainOptions a = averagedOptions(freshDir("ema_straight"));
  Trainer straight(a, classes, source, {});
  straight.run();
  TrainOptions b = a;
  b.out_dir = freshDir("ema_resumed");
  const auto resumed = interruptedAndResumed(b, classes, source, 3);
  Trainer& second = *resumed;
  ASSERT_TRUE(second.averagedNetwork()) << "the checkpoint of step 3 holds the average";
  second.run();
  auto pa = straight.averagedNetwork()->named_parameters();
  for (const auto& p : second.averagedNetwork()->named_parameters())
    EXPECT_TRUE(torch::equal(p.value(), pa[p.key()])) << p.key();
  const auto read = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string ema_a = read(a.out_dir + "/final_ema.smac"), ema_b = read(b.out_dir + "/final_ema.smac");
  ASSERT_FALSE(ema_a.empty());
  EXPECT_EQ(ema_a, ema_b);
  EXPECT_NE(ema_a, read(a.out_dir + "/final.smac"));
  const LoadedModel m = readModel(a.out_dir + "/final_ema.smac", classes.numClasses());
  EXPECT_EQ(m.info.notes.at("ema_start"), "1");
  // Resumed with the average off, the run drops it rather than keeping a frozen one.
  TrainOptions off = b;
  off.ema_decay = 0;
  Trainer third(off, classes, source, {});
  ASSERT_TRUE(third.resume());
  EXPECT_FALSE(third.averagedNetwork());
}

// Training in float64: the network and its average in double, the model files in float32
// (the double weights rounded), and --resume continues from the double weights exactly.
TEST(Training, Float64ResumesExactlyAndWritesFloat32Models) {
  if (!std::filesystem::exists(kSample + ".bin")) GTEST_SKIP() << "no " << kSample << ".bin";
  const LabeledScan scan = sampleScan();
  const auto source = [&](std::uint64_t) { return scan; };
  const ClassConfig classes = ClassConfig::loadDefault();
  TrainOptions a = averagedOptions(freshDir("f64_straight"));
  a.precision = torch::kDouble;
  Trainer straight(a, classes, source, {});
  straight.run();
  TrainOptions b = a;
  b.out_dir = freshDir("f64_resumed");
  const auto resumed = interruptedAndResumed(b, classes, source, 3);
  Trainer& second = *resumed;
  second.run();
  const auto same = [](SmacNet& x, SmacNet& y) {
    auto py = y->named_parameters();
    for (const auto& p : x->named_parameters()) {
      EXPECT_EQ(p.value().scalar_type(), torch::kDouble) << p.key();
      EXPECT_TRUE(torch::equal(p.value(), py[p.key()])) << p.key();
    }
    auto by = y->named_buffers();
    for (const auto& q : x->named_buffers()) EXPECT_TRUE(torch::equal(q.value(), by[q.key()])) << q.key();
  };
  same(second.network(), straight.network());
  ASSERT_TRUE(second.averagedNetwork());
  same(second.averagedNetwork(), straight.averagedNetwork());
  const LoadedModel m = readModel(a.out_dir + "/final.smac", classes.numClasses());
  auto trained = straight.network()->named_parameters();
  for (const auto& p : m.net->named_parameters()) {
    EXPECT_EQ(p.value().scalar_type(), torch::kFloat) << p.key();
    EXPECT_TRUE(torch::equal(p.value(), trained[p.key()].to(torch::kFloat))) << p.key();
  }
}

TEST(Training, LearningRateSchedule) {
  TrainOptions o;
  o.lr = 0.01;
  o.steps = 1100;
  o.warmup_steps = 100;
  o.final_lr_ratio = 0.01;
  EXPECT_NEAR(learningRate(o, 0), 0.0001, 1e-12);
  EXPECT_NEAR(learningRate(o, 99), 0.01, 1e-12);
  EXPECT_NEAR(learningRate(o, 100), 0.01, 1e-12);
  EXPECT_NEAR(learningRate(o, 600), 0.01 * (0.01 + 0.99 * 0.5), 1e-9);
  EXPECT_NEAR(learningRate(o, 1100), 0.0001, 1e-12);
}

namespace {
// A 2 x 100 example: class 1 (road) in every pixel of row 0 and class 7 in one pixel at
// column 90 of row 1; nothing else labelled.
TrainingExample rareClassExample() {
  TrainingExample ex;
  ex.height = 2;
  ex.width = 100;
  ex.semantic.assign(200, 0);
  for (int c = 0; c < 100; ++c) ex.semantic[c] = 1;
  ex.semantic[100 + 90] = 7;
  return ex;
}

double shareContaining(const TrainingExample& ex, int column, int width, double class_share) {
  std::mt19937_64 rng(11);
  int hits = 0;
  const int draws = 400;
  for (int i = 0; i < draws; ++i) {
    const int c0 = chooseCropColumn(ex, width, class_share, rng);
    EXPECT_GE(c0, 0);
    EXPECT_LE(c0, ex.width - width);
    if (c0 <= column && column < c0 + width) ++hits;
  }
  return static_cast<double>(hits) / draws;
}
}  // namespace

TEST(TrainingData, ClassBalancedCropsSeeTheRareClassAsOftenAsTheCommonOne) {
  const TrainingExample ex = rareClassExample();
  // Uniform crops of 20 columns contain column 90 with probability 20 / 81; class-balanced
  // crops pick class 7 half the time and then always contain it.
  const double uniform = shareContaining(ex, 90, 20, 0.0);
  const double balanced = shareContaining(ex, 90, 20, 1.0);
  EXPECT_LT(uniform, 0.35);
  EXPECT_GT(balanced, 0.5);
  // At the image's edges the crop is clamped into the image.
  TrainingExample edge = rareClassExample();
  edge.semantic[100 + 90] = 0;
  edge.semantic[100 + 99] = 7;
  EXPECT_GT(shareContaining(edge, 99, 20, 1.0), 0.5);
}

TEST(TrainingData, PlainCropsDrawOneNumberAsBefore) {
  // With share 0 the column is the one std::uniform_int_distribution gives, so runs and
  // checkpoints made before the option existed resume identically.
  const TrainingExample ex = rareClassExample();
  std::mt19937_64 a(5), b(5);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(chooseCropColumn(ex, 30, 0.0, a), std::uniform_int_distribution<int>(0, 70)(b));
  EXPECT_EQ(a(), b());
}

TEST(TrainingData, ClassBalancedCropsOfAnUnlabelledImageAreUniform) {
  TrainingExample ex = rareClassExample();
  std::fill(ex.semantic.begin(), ex.semantic.end(), 0);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 50; ++i) {
    const int c0 = chooseCropColumn(ex, 100, 1.0, rng);
    EXPECT_EQ(c0, 0);
  }
  EXPECT_THROW(chooseCropColumn(ex, 101, 0.5, rng), Error);
  EXPECT_THROW(chooseCropColumn(ex, 0, 0.5, rng), Error);
}

TEST(TrainingData, RemissionDropoutFlattensTheRemissionOfAScan) {
  const LabeledScan scan = sampleScan();
  ASSERT_GT(scan.cloud.size(), 100u);
  AugmentParams always;
  always.remission_dropout = 1.0;
  std::mt19937_64 rng(3);
  const LabeledScan flat = augment(scan, always, rng);
  double sum = 0;
  for (const auto& p : scan.cloud.points) sum += p.intensity;
  const float mean = static_cast<float>(sum / static_cast<double>(scan.cloud.size()));
  for (const auto& p : flat.cloud.points) ASSERT_FLOAT_EQ(p.intensity, mean);
  EXPECT_EQ(flat.labels, scan.labels);

  // Off (the default): the remission is kept, and the geometry is the same as with the
  // knob on but not firing, since an off knob draws no number.
  std::mt19937_64 a(5), b(5);
  const LabeledScan kept = augment(scan, AugmentParams(), a);
  bool varied = false;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    ASSERT_EQ(kept.cloud.points[i].intensity, scan.cloud.points[i].intensity);
    varied = varied || kept.cloud.points[i].intensity != kept.cloud.points[0].intensity;
  }
  EXPECT_TRUE(varied);
  AugmentParams never;
  never.remission_dropout = 1e-300;  // on, but never fires
  const LabeledScan drawn = augment(scan, never, b);
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    ASSERT_EQ(drawn.cloud.points[i].x, kept.cloud.points[i].x);
    ASSERT_EQ(drawn.cloud.points[i].intensity, scan.cloud.points[i].intensity);
  }
}

// The model file says how the remission was seen in training: per-pixel without dropout,
// the scan's mean with dropout 1, both (two passes averaged) in between.
TEST(Training, ModelInfoRecordsTheRemissionInputOfTheDropout) {
  const LabeledScan scan = sampleScan();
  const auto input = [&](double dropout) {
    TrainOptions o = tinyOptions(freshDir("remission_input"));
    o.augment.remission_dropout = dropout;
    const Trainer trainer(o, ClassConfig::loadDefault(), [&](std::uint64_t) { return scan; }, {});
    std::filesystem::remove_all(o.out_dir);
    return trainer.modelInfo().remission_input;
  };
  EXPECT_EQ(input(0.0), ModelInfo::RemissionInput::kPerPixel);
  EXPECT_EQ(input(0.5), ModelInfo::RemissionInput::kBoth);
  EXPECT_EQ(input(1.0), ModelInfo::RemissionInput::kScanMean);
}
