#include "pcl_smac/net/trainer.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>

#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/read_file.h"
#include "header_fields.h"
#include "pcl_smac/net/net_backend.h"
#include "pcl_smac/net/distributed.h"
#include "pcl_smac/net/training_step.h"

namespace pcl_smac::net {
namespace {
const char* const kCheckpointMagic = "pcl_smac-checkpoint 1";

std::mt19937_64 stepRng(std::uint64_t seed, int step, int item) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(step), static_cast<std::uint32_t>(item), 0x5eedu};
  return std::mt19937_64(seq);
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
}  // namespace

std::string csvHeader() {
  return "step,lr,total,wce,lovasz,tv,offset,repel,attract,val_pq,val_pq_things,val_pq_stuff,val_miou,seconds";
}

double learningRate(const TrainOptions& o, int step) {
  if (o.warmup_steps > 0 && step < o.warmup_steps) return o.lr * (step + 1) / o.warmup_steps;
  const double span = std::max(1, o.steps - o.warmup_steps);
  const double t = std::min(1.0, (step - o.warmup_steps) / span);
  const double lo = o.lr * o.final_lr_ratio;
  return lo + 0.5 * (o.lr - lo) * (1.0 + std::cos(M_PI * t));
}

Trainer::Trainer(TrainOptions options, ClassConfig classes, ScanSource source, std::vector<LabeledScan> validation)
    : opt_(std::move(options)),
      classes_(std::move(classes)),
      source_(std::move(source)),
      validation_(std::move(validation)),
      projection_(opt_.sensor) {
  if (opt_.batch < 1) throw Error("training: batch size must be at least 1");
  if (opt_.crop_width < 0 || opt_.crop_width > opt_.sensor.width)
    throw Error("training: crop width must be in [0, " + std::to_string(opt_.sensor.width) + "]");
  if (!(opt_.class_crop_share >= 0 && opt_.class_crop_share <= 1))
    throw Error("training: class-balanced crop share must be in [0, 1]");
  if (opt_.scan_reuse < 1) throw Error("training: scan reuse must be at least 1");
  if (opt_.out_dir.empty()) throw Error("training: no output directory");
  if (!(opt_.ema_decay >= 0 && opt_.ema_decay < 1)) throw Error("training: EMA decay must be in [0, 1)");
  if (opt_.ema_start < 0) throw Error("training: EMA start step must not be negative");
  if (opt_.precision != torch::kFloat && opt_.precision != torch::kDouble)
    throw Error("training: the precision must be float32 or float64");
  opt_.net.num_classes = classes_.numClasses();
  torch::set_num_threads(std::max(1, opt_.threads));
  torch::manual_seed(opt_.seed);
  net_ = SmacNet(opt_.net);
  if (opt_.precision != torch::kFloat) net_->to(opt_.precision);  // the float32 initial values, exactly
  net_->train();
  // Every gradient defined from the start. zero_grad() keeps a defined gradient defined
  // (zeroed), and SGD skips parameters whose gradient is undefined: without this, a branch
  // unused by the first batches (no instance in the crop) would get weight decay and
  // momentum updates in an uninterrupted run but not in one resumed from a checkpoint.
  for (auto& p : net_->parameters()) p.mutable_grad() = torch::zeros_like(p);
  optimizer_ = std::make_unique<torch::optim::SGD>(
      net_->parameters(),
      torch::optim::SGDOptions(opt_.lr).momentum(opt_.momentum).weight_decay(opt_.weight_decay));
  const auto w = classWeightsFromFrequencies(classes_.trainFrequencies(), classes_.ignoredIds(), 1e-3,
                                            opt_.class_weight_power);
  class_weights_ = torch::tensor(w, torch::kFloat).to(opt_.precision);
  std::filesystem::create_directories(opt_.out_dir);
}

Trainer::~Trainer() = default;

ModelInfo Trainer::modelInfo() const {
  ModelInfo info;
  info.config = opt_.net;
  info.sensor = opt_.sensor;
  info.normalization = projection_.normalization();
  info.sma = opt_.sma;
  info.bfs_radius = opt_.bfs_radius;
  // A model that saw only flattened remission reads it flattened; one that saw both kinds
  // of input runs on both and averages them.
  if (opt_.augment.remission_dropout >= 1.0) info.remission_input = ModelInfo::RemissionInput::kScanMean;
  else if (opt_.augment.remission_dropout > 0.0) info.remission_input = ModelInfo::RemissionInput::kBoth;
  info.notes = opt_.notes;
  info.notes["step"] = std::to_string(step_);
  info.notes["seed"] = std::to_string(opt_.seed);
  // No wall time here: a resumed run must write the same bytes as an uninterrupted one.
  // The time is in log.csv's last column.
  return info;
}

LabeledScan Trainer::scanAt(std::uint64_t index) {
  auto it = cache_.find(index);
  if (it == cache_.end()) {
    it = cache_.emplace(index, std::make_shared<LabeledScan>(source_(index))).first;
    while (cache_.size() > static_cast<std::size_t>(2 * opt_.batch + 2)) cache_.erase(cache_.begin());
  }
  return *it->second;
}

namespace {
// The batch's floating-point tensors in the training precision (collate makes float32).
Batch inPrecision(Batch b, torch::ScalarType dtype) {
  if (dtype == torch::kFloat) return b;
  b.input = b.input.to(dtype);
  b.geometry = b.geometry.to(dtype);
  b.offset = b.offset.to(dtype);
  for (auto& c : b.centroids) c = c.to(dtype);
  return b;
}
}  // namespace

Batch Trainer::makeBatch(int step) {
  std::vector<TrainingExample> examples;
  const auto [first, items] = batchItems();  // this rank's items of the step's batch of `items`
  for (int b = first; b < first + opt_.batch; ++b) {
    const std::uint64_t index =
        (static_cast<std::uint64_t>(step) * items + b) / static_cast<std::uint64_t>(opt_.scan_reuse);
    auto rng = stepRng(opt_.seed, step, b);
    const LabeledScan raw = scanAt(index);
    // Laser rows come from the runs of the scan as stored: turning and mirroring keep the
    // point order, not the azimuth where each run starts.
    const std::vector<LaserRun> runs = opt_.sensor.rowsByLaser() ? splitLaserRuns(raw.cloud) : std::vector<LaserRun>();
    const LabeledScan scan = augment(raw, opt_.augment, rng);
    const RangeImage image = projection_.project(scan.cloud, runs);
    TrainingExample ex = makeExample(image, scan, classes_);
    if (opt_.crop_width > 0 && opt_.crop_width < ex.width) {
      ex = cropColumns(ex, chooseCropColumn(ex, opt_.crop_width, opt_.class_crop_share, rng), opt_.crop_width);
    }
    examples.push_back(std::move(ex));
  }
  return inPrecision(collate(examples), opt_.precision);
}

namespace {
LossRow stepWithBatch(SmacNet& net, torch::optim::SGD& opt, const Batch& batch, const torch::Tensor& cw,
                      const TrainOptions& o, int step, ProcessGroup* group) {
  const double lr = learningRate(o, step);
  for (auto& group : opt.param_groups())
    static_cast<torch::optim::SGDOptions&>(group.options()).lr(lr);
  net->train();
  LossTerms t = group ? distributedLosses(*group, net, batch, cw, o.loss, o.sma)
                      : computeLosses(net, batch, cw, o.loss, o.sma);
  opt.zero_grad();
  t.total.backward();
  if (group) allReduceGradients(*group, net);
  torch::nn::utils::clip_grad_norm_(net->parameters(), 10.0);
  opt.step();
  LossRow r;
  r.step = step + 1;
  r.lr = lr;
  r.total = t.total.item<double>();
  r.wce = t.wce.item<double>();
  r.lovasz = t.lovasz.item<double>();
  r.tv = t.tv.item<double>();
  r.offset = t.offset.item<double>();
  r.repel = t.repel.item<double>();
  r.attract = t.attract.item<double>();
  return r;
}
}  // namespace

LossRow Trainer::trainStep(int step) {
  const Batch batch = makeBatch(step);
  LossRow r = stepWithBatch(net_, *optimizer_, batch, class_weights_, opt_, step, group_.get());
  step_ = step + 1;
  updateAverage();
  return r;
}

PanopticParams Trainer::pipelineParams() const {
  PanopticParams p;
  p.instance.sma = opt_.sma;
  p.instance.bfs_radius = static_cast<float>(opt_.bfs_radius);
  p.instance.bfs_radius_by_class = opt_.bfs_radius_by_class;
  return p;
}

PanopticResults Trainer::validate(const TrainCallbacks& cb) {
  PanopticEvaluator evaluator(classes_);
  // Inference runs in float32 (its fused kernels are float-only): a copy when training in float64.
  SmacNet net = opt_.precision == torch::kFloat ? net_ : copyOfNetwork(net_, opt_.net);
  auto backend = std::make_shared<NetBackend>(LoadedModel{net, modelInfo()}, "training");
  const PanopticPipeline pipeline(backend, classes_, pipelineParams(), opt_.sensor);
  for (std::size_t i = 0; i < validation_.size(); ++i) {
    evaluator.addScan(pipeline.segment(validation_[i].cloud).labels, validation_[i].labels);
    if (cb.on_validation_progress) cb.on_validation_progress(i + 1, validation_.size());
  }
  net_->train();
  return evaluator.results();
}

void Trainer::updateAverage() {
  if (opt_.ema_decay <= 0 || step_ < opt_.ema_start) return;
  if (!ema_) {
    ema_ = copyOfNetwork(net_, opt_.net, opt_.precision);
    return;
  }
  torch::NoGradGuard no_grad;
  const double d = opt_.ema_decay;
  const auto blend = [d](const torch::OrderedDict<std::string, torch::Tensor>& from,
                         torch::OrderedDict<std::string, torch::Tensor> to) {
    for (const auto& item : from) {
      torch::Tensor& avg = to[item.key()];
      if (avg.is_floating_point())
        avg.mul_(d).add_(item.value(), 1.0 - d);
      else
        avg.copy_(item.value());  // counters (BatchNorm's num_batches_tracked)
    }
  };
  blend(net_->named_parameters(), ema_->named_parameters());
  blend(net_->named_buffers(), ema_->named_buffers());
}

ModelInfo Trainer::averageInfo() const {
  ModelInfo info = modelInfo();
  info.notes["ema_decay"] = fmt(opt_.ema_decay);
  info.notes["ema_start"] = std::to_string(opt_.ema_start);
  return info;
}

void Trainer::writeCsv() const {
  std::string text = csvHeader() + "\n";
  for (const auto& r : csv_) text += r + "\n";
  writeFileAtomic(opt_.out_dir + "/log.csv", text.data(), text.size());
}

namespace {
// The floating-point parameters and buffers of `net`, in a fixed order.
std::vector<torch::Tensor> floatingState(SmacNet& net) {
  std::vector<torch::Tensor> t;
  for (auto& p : net->parameters()) t.push_back(p);
  for (auto& b : net->buffers())
    if (b.is_floating_point()) t.push_back(b);
  return t;
}

// The weights of the network and of its average in their own precision, by index (the
// checkpoint's models are float32, like every model file).
std::string exactWeights(SmacNet& net, SmacNet& average) {
  torch::serialize::OutputArchive oa;
  const auto write = [&oa](const std::string& prefix, SmacNet& n) {
    const auto t = floatingState(n);
    for (std::size_t i = 0; i < t.size(); ++i) oa.write(prefix + std::to_string(i), t[i].detach());
  };
  write("net_", net);
  if (average) write("average_", average);
  std::ostringstream os;
  oa.save_to(os);
  return os.str();
}

void readExactWeights(const char* data, std::size_t size, const std::string& path, SmacNet& net, SmacNet& average) {
  try {
    torch::serialize::InputArchive ia;
    ia.load_from(data, size);
    const auto read = [&](const std::string& prefix, SmacNet& n) {
      torch::NoGradGuard no_grad;
      auto t = floatingState(n);
      for (std::size_t i = 0; i < t.size(); ++i) {
        torch::Tensor v;
        if (!ia.try_read(prefix + std::to_string(i), v) || v.sizes() != t[i].sizes())
          throw fileError(path, "the float64 weights do not match the network");
        t[i].copy_(v);
      }
    };
    read("net_", net);
    if (average) read("average_", average);
  } catch (const c10::Error& e) {
    throw fileError(path, std::string("float64 weights unreadable: ") + e.what_without_backtrace());
  }
}
}  // namespace

void Trainer::saveCheckpoint() {
  const std::string model = serializeModel(net_, modelInfo());
  // The SGD momentum buffers by parameter index. (LibTorch's Optimizer::save keys its state
  // by the address of each parameter's TensorImpl, so its bytes differ from run to run.)
  torch::serialize::OutputArchive oa;
  const auto params = net_->parameters();
  auto& state = optimizer_->state();
  for (std::size_t i = 0; i < params.size(); ++i) {
    const auto it = state.find(c10::guts::to_string(params[i].unsafeGetTensorImpl()));
    if (it == state.end()) continue;
    const auto& sgd = static_cast<const torch::optim::SGDParamState&>(*it->second);
    if (sgd.momentum_buffer().defined()) oa.write("momentum_" + std::to_string(i), sgd.momentum_buffer());
  }
  std::ostringstream os;
  oa.save_to(os);
  const std::string optim = os.str();
  const std::string ema = ema_ ? serializeModel(ema_, averageInfo()) : std::string();
  const std::string exact = opt_.precision == torch::kFloat ? std::string() : exactWeights(net_, ema_);
  std::ostringstream h;
  h.precision(17);
  // Only what the steps determine (no wall time), so the bytes depend on the step alone;
  // 17 digits round-trip every double exactly.
  h << kCheckpointMagic << "\nstep " << step_ << "\nbest_pq " << best_pq_ << "\nlog_interval_steps " << acc_n_
    << "\nlog_interval_sums " << acc_.lr << "," << acc_.total << "," << acc_.wce << "," << acc_.lovasz << ","
    << acc_.tv << "," << acc_.offset << "," << acc_.repel << "," << acc_.attract << "\nmodel_bytes " << model.size()
    << "\noptim_format momentum_by_index\noptim_bytes " << optim.size();
  if (ema_) h << "\nema_bytes " << ema.size();
  if (!exact.empty()) h << "\nweights_float64_bytes " << exact.size();
  h << "\nend\n";
  const std::string bytes = h.str() + model + optim + ema + exact;
  writeFileAtomic(opt_.out_dir + "/checkpoint.ckpt", bytes.data(), bytes.size());
}

bool Trainer::resume() {
  const std::string path = opt_.out_dir + "/checkpoint.ckpt";
  if (!std::filesystem::exists(path)) return false;
  const std::string bytes = readWholeFile(path, "checkpoint");
  std::istringstream in(bytes);
  std::string line;
  if (!std::getline(in, line) || line != kCheckpointMagic) throw fileError(path, "not a pcl_smac checkpoint");
  std::map<std::string, std::string> kv;
  const bool ended = detail::readHeaderFields(in, kv, path);
  if (!ended || !kv.count("model_bytes") || !kv.count("optim_bytes"))
    throw fileError(path, "truncated checkpoint header");
  const std::size_t mb = detail::countField(kv, "model_bytes", path), ob = detail::countField(kv, "optim_bytes", path);
  const std::size_t eb = kv.count("ema_bytes") ? detail::countField(kv, "ema_bytes", path) : 0;
  const std::size_t xb = kv.count("weights_float64_bytes") ? detail::countField(kv, "weights_float64_bytes", path) : 0;
  const std::size_t off = static_cast<std::size_t>(in.tellg());
  if (bytes.size() < off + mb + ob + eb + xb) throw fileError(path, "truncated checkpoint");
  LoadedModel m = parseModel(bytes.substr(off, mb), path, classes_.numClasses());
  if (m.info.config.describe() != opt_.net.describe())
    throw fileError(path, "checkpoint architecture (" + m.info.config.describe() + ") differs from the requested (" +
                              opt_.net.describe() + ")");
  copyWeights(m.net, net_);
  net_->train();
  try {
    torch::serialize::InputArchive ia;
    ia.load_from(bytes.data() + off + mb, ob);
    if (kv["optim_format"] == "momentum_by_index") {
      const auto params = net_->parameters();
      auto& state = optimizer_->state();
      state.clear();
      for (std::size_t i = 0; i < params.size(); ++i) {
        torch::Tensor buffer;
        if (!ia.try_read("momentum_" + std::to_string(i), buffer)) continue;
        if (buffer.sizes() != params[i].sizes())
          throw fileError(path, "momentum buffer " + std::to_string(i) + " does not match its parameter");
        auto sgd = std::make_unique<torch::optim::SGDParamState>();
        sgd->momentum_buffer(buffer.to(params[i].scalar_type()));
        state[c10::guts::to_string(params[i].unsafeGetTensorImpl())] = std::move(sgd);
      }
    } else {
      optimizer_->load(ia);  // checkpoints written before optim_format
    }
  } catch (const c10::Error& e) {
    throw fileError(path, std::string("optimizer state unreadable: ") + e.what_without_backtrace());
  }
  try {
    step_ = std::stoi(kv.at("step"));
    best_pq_ = std::stod(kv.at("best_pq"));
    acc_ = LossRow();
    acc_n_ = 0;
    if (kv.count("log_interval_steps")) {
      acc_n_ = std::stoi(kv["log_interval_steps"]);
      std::vector<double> v;
      std::stringstream sums(kv.at("log_interval_sums"));
      std::string item;
      while (std::getline(sums, item, ',')) v.push_back(std::stod(item));
      if (v.size() != 8) throw fileError(path, "log_interval_sums needs 8 values");
      acc_.lr = v[0], acc_.total = v[1], acc_.wce = v[2], acc_.lovasz = v[3];
      acc_.tv = v[4], acc_.offset = v[5], acc_.repel = v[6], acc_.attract = v[7];
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw fileError(path, std::string("malformed checkpoint header: ") + e.what());
  }
  if (step_ < 0 || step_ > opt_.steps)
    throw fileError(path, "checkpoint at step " + std::to_string(step_) + " of a run of " +
                              std::to_string(opt_.steps) + " steps");
  // The moving average, when this run keeps one from here on. Checkpoints without one, or a
  // run that turns it on at a resume, start it at their next step; --ema-decay 0 drops it.
  ema_ = nullptr;
  if (eb > 0 && opt_.ema_decay > 0 && step_ >= opt_.ema_start) {
    LoadedModel avg = parseModel(bytes.substr(off + mb + ob, eb), path + " (weight average)", classes_.numClasses());
    ema_ = copyOfNetwork(avg.net, opt_.net, opt_.precision);
  }
  // A float64 run continues from its float64 weights (a float32 one from the models).
  if (xb > 0 && opt_.precision == torch::kDouble)
    readExactWeights(bytes.data() + off + mb + ob + eb, xb, path, net_, ema_);
  // The provenance notes (the command that started the run...) stay those of the start.
  for (const auto& [k, v] : m.info.notes)
    if (k != "step" && k != "seed" && k != "train_seconds") opt_.notes[k] = v;
  // Keep the CSV rows up to the checkpoint's step; the wall time continues from the last
  // of them (checkpoints written before the time left them carry a 'seconds' line).
  csv_.clear();
  seconds_ = 0;
  const std::string csv_path = opt_.out_dir + "/log.csv";
  std::ifstream csv(csv_path);
  std::string row;
  std::getline(csv, row);
  try {
    while (std::getline(csv, row)) {
      if (row.empty() || std::stoi(row.substr(0, row.find(','))) > step_) continue;
      csv_.push_back(row);
      seconds_ = std::stod(row.substr(row.rfind(',') + 1));
    }
  } catch (const std::exception&) {
    throw fileError(csv_path, "malformed row '" + row + "'");
  }
  try {
    if (kv.count("seconds")) seconds_ = std::stod(kv["seconds"]);
  } catch (const std::exception&) {
    throw fileError(path, "header field 'seconds' is not a number: '" + kv["seconds"] + "'");
  }
  return true;
}

void Trainer::run(const TrainCallbacks& cb, int stop_at) {
  const int end = stop_at > 0 ? std::min(stop_at, opt_.steps) : opt_.steps;
  using Clock = std::chrono::steady_clock;
  auto t_last = Clock::now();
  const auto tick = [&]() {
    const auto now = Clock::now();
    seconds_ += std::chrono::duration<double>(now - t_last).count();
    t_last = now;
  };
  LossRow& acc = acc_;
  int& acc_n = acc_n_;
  std::future<Batch> next;
  if (step_ < end) next = std::async(std::launch::async, [this, s = step_] { return makeBatch(s); });
  while (step_ < end) {
    const Batch batch = next.get();
    if (step_ + 1 < end)
      next = std::async(std::launch::async, [this, s = step_ + 1] { return makeBatch(s); });
    const LossRow r = stepWithBatch(net_, *optimizer_, batch, class_weights_, opt_, step_, group_.get());
    ++step_;
    updateAverage();
    tick();
    acc.lr = r.lr;
    acc.total += r.total, acc.wce += r.wce, acc.lovasz += r.lovasz, acc.tv += r.tv;
    acc.offset += r.offset, acc.repel += r.repel, acc.attract += r.attract;
    ++acc_n;
    if (cb.on_step) cb.on_step(step_, r);
    const bool last = step_ == opt_.steps;
    const bool do_val = !validation_.empty() && ((opt_.validate_every > 0 && step_ % opt_.validate_every == 0) || last);
    std::string val = ",,,";
    if (do_val) {
      if (next.valid()) next.wait();
      const PanopticResults s = validate(cb);
      tick();
      const bool best = s.pq > best_pq_;
      if (best) {
        best_pq_ = s.pq;
        ModelInfo info = modelInfo();
        info.notes["val_pq"] = fmt(s.pq);
        info.notes["val_pq_things"] = fmt(s.pq_things);
        info.notes["val_miou"] = fmt(s.miou);
        saveModel(opt_.out_dir + "/best.smac", net_, info);
      }
      val = fmt(s.pq) + "," + fmt(s.pq_things) + "," + fmt(s.pq_stuff) + "," + fmt(s.miou);
      if (cb.on_validation) cb.on_validation(step_, s, best);
    }
    if (writes() && (step_ % opt_.log_every == 0 || do_val || last)) {
      const double n = std::max(1, acc_n);
      std::ostringstream row;
      row << step_ << "," << fmt(acc.lr) << "," << fmt(acc.total / n) << "," << fmt(acc.wce / n) << ","
          << fmt(acc.lovasz / n) << "," << fmt(acc.tv / n) << "," << fmt(acc.offset / n) << ","
          << fmt(acc.repel / n) << "," << fmt(acc.attract / n) << "," << (do_val ? val : std::string(",,,"))
          << "," << fmt(seconds_);
      csv_.push_back(row.str());
      acc = LossRow();
      acc_n = 0;
      writeCsv();
    }
    if (writes() && (step_ % opt_.checkpoint_every == 0 || last || step_ == end)) {
      if (next.valid()) next.wait();
      saveCheckpoint();
      if (cb.on_checkpoint) cb.on_checkpoint(step_, opt_.out_dir + "/checkpoint.ckpt");
    }
  }
  if (step_ == opt_.steps && writes()) {
    saveModel(opt_.out_dir + "/final.smac", net_, modelInfo());
    if (ema_) saveModel(opt_.out_dir + "/final_ema.smac", ema_, averageInfo());
  }
}

}  // namespace pcl_smac::net
