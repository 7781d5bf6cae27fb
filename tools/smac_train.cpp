// smac_train: trains the SMAC-Seg network (pcl_smac::net) on simulated HDL-64E scans drawn
// in memory, or on the train split of a SemanticKITTI directory, with periodic validation
// on held-out scans, a CSV log, atomic checkpoints (--resume continues exactly) and a PNG
// of the curves at the end.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/tool_main.h"
#include "pcl_smac/core/read_file.h"
#include "pcl_smac/core/atomic_file.h"
#include "pcl_smac/core/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io.h"
#include "pcl_smac/net/backend.h"
#include "pcl_smac/net/trainer.h"
#include "pcl_smac/net/training_plot.h"
#ifdef PCL_SMAC_HAVE_SIM
#include "pcl_smac/sim/simulator.h"
#endif

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {
// One line per invocation of a run directory ("from step N: command"): the model files'
// note_command keeps the first one only (a resume must write the same bytes as an
// uninterrupted run), so the history of resumes and schedule changes lives here.
void appendInvocation(const std::string& path, int step, const std::string& command) {
  std::string text;
  if (std::filesystem::exists(path)) text = pcl_smac::readWholeFile(path, "invocation list");
  text += "from step " + std::to_string(step) + ": " + command + "\n";
  pcl_smac::writeFileAtomic(path, text.data(), text.size());
}


// Validation seeds start here; training draws seeds 1 .. steps*batch/reuse (far below).
constexpr std::uint64_t kValidationSeedBase = 1000000000ULL;

struct KittiFrame {
  std::string scan, label;
};

std::vector<KittiFrame> kittiFrames(const std::string& root, const std::vector<int>& sequences) {
  SemanticKittiDataset ds(root);
  std::vector<KittiFrame> frames;
  const auto present = ds.sequences();
  for (const int s : sequences) {
    if (std::find(present.begin(), present.end(), s) == present.end()) continue;
    for (const auto& name : ds.scanNames(s))
      if (ds.hasLabels(s, name)) frames.push_back({ds.scanPath(s, name), ds.labelPath(s, name)});
  }
  return frames;
}

net::LabeledScan readFrame(const KittiFrame& f) {
  net::LabeledScan s;
  readBin(f.scan, s.cloud);
  s.labels = readLabels(f.label, static_cast<long long>(s.cloud.size()));
  return s;
}

std::string formatScores(const PanopticResults& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "PQ %.3f  PQ-th %.3f  PQ-st %.3f  mIoU %.3f", s.pq, s.pq_things, s.pq_stuff, s.miou);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_train", [&]() {
    net::TrainOptions o;
    std::string out, kitti, preset, shape, sensor_name, config_path, real_dir;
    int val_scans = 20, width = 0;
    bool resume = false;
    po::options_description opts("Usage: smac_train --out DIR [--kitti ROOT] [options]");
    opts.add_options()("help,h", "show this help")
        ("out", po::value(&out), "run directory (checkpoint.ckpt, log.csv, best.smac, final.smac, curves.png, curves.svg)")
        ("kitti", po::value(&kitti), "train on the YAML's train split of this SemanticKITTI root (default: simulator)")
        ("resume", po::bool_switch(&resume), "continue from DIR/checkpoint.ckpt (exactly)")
        ("steps", po::value(&o.steps)->default_value(4000), "optimisation steps")
        ("batch", po::value(&o.batch)->default_value(2), "crops per step")
        ("crop", po::value(&o.crop_width)->default_value(512), "crop width in columns (0 = full image)")
        ("class-crops", po::value(&o.class_crop_share)->default_value(0.5),
         "share of crops centred on a pixel of a class drawn uniformly from those present (0-1)")
        ("scan-reuse", po::value(&o.scan_reuse)->default_value(4), "crops taken from each scan")
        ("lr", po::value(&o.lr)->default_value(0.01), "peak learning rate (SGD, momentum 0.9)")
        ("weight-decay", po::value(&o.weight_decay)->default_value(1e-5), "weight decay")
        ("class-weight-power", po::value(&o.class_weight_power)->default_value(0.5),
         "cross-entropy class weights (content + 0.001)^-power: 0.5 or 1 (RangeNet++)")
        ("warmup", po::value(&o.warmup_steps)->default_value(100), "linear warm-up steps before the cosine decay")
        ("ema-decay", po::value(&o.ema_decay)->default_value(0.0),
         "moving average of the weights, ema = d ema + (1 - d) w after each step, written as final_ema.smac (0: off)")
        ("ema-start", po::value(&o.ema_start)->default_value(0), "first step of the weight average")
        ("seed", po::value(&o.seed)->default_value(1), "seed of initialisation, scan order, augmentation and crops")
        ("threads", po::value(&o.threads)->default_value(2), "LibTorch threads")
        ("preset", po::value(&preset)->default_value("cpu"), "network preset: cpu (shipped) or paper")
        ("width", po::value(&width)->default_value(0), "override the base width of the preset")
        ("clsa-shape", po::value(&shape)->default_value("cross"), "cross, diamond, square, square-dilated")
        ("sensor", po::value(&sensor_name)->default_value("hdl64"), "sensor preset or YAML")
        ("bfs-radius", po::value(&o.bfs_radius)->default_value(0.75), "one BFS radius for every class in validation, m (default: the pipeline's per-class radii)")
        ("checkpoint-every", po::value(&o.checkpoint_every)->default_value(200), "steps between checkpoints")
        ("validate-every", po::value(&o.validate_every)->default_value(500), "steps between validations (0: end)")
        ("val-scans", po::value(&val_scans)->default_value(20), "held-out scans for validation")
        ("log-every", po::value(&o.log_every)->default_value(10), "steps per CSV row")
        ("real", po::value(&real_dir), "SemanticKITTI root of real frames scored at the end (e.g. ../shared/data/semantickitti)");
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts);
    if (!vm) return 0;  // --help
    if (out.empty()) throw tools::UsageError{"need --out DIR"};
    for (const std::string* input : {&kitti, &real_dir})
      if (!input->empty() && samePath(out, *input))
        throw fileError(out, "the run directory must not be the dataset " + *input + " (it would write into it)");
    if (std::filesystem::exists(out) && !std::filesystem::is_directory(out))
      throw fileError(out, "exists and is not a directory; --out names the run directory");
    o.out_dir = out;
    if (!(*vm)["bfs-radius"].defaulted()) o.bfs_radius_by_class.clear();  // one radius asked for
    o.net = net::NetConfig::preset(preset);
    if (width > 0) o.net.base_width = width;
    o.net.clsa_shape = net::parseNeighbourhoodShape(shape);
    o.sensor = SensorParams::fromNameOrFile(sensor_name);
    const ClassConfig classes = ClassConfig::loadDefault();
    {
      std::ostringstream cmd;
      for (int i = 0; i < argc; ++i) cmd << (i ? " " : "") << argv[i];
      o.notes["command"] = cmd.str();
    }

    net::ScanSource source;
    std::vector<net::LabeledScan> validation;
    if (!kitti.empty()) {
      const auto frames = kittiFrames(kitti, classes.split("train"));
      if (frames.empty()) throw fileError(kitti, "no labelled scans in the train split sequences");
      const std::uint64_t seed = o.seed;
      source = [frames, seed](std::uint64_t index) {
        // A fresh permutation of the frames for every pass.
        const std::uint64_t n = frames.size(), epoch = index / n;
        std::vector<std::size_t> perm(n);
        std::iota(perm.begin(), perm.end(), 0);
        std::mt19937_64 rng(seed * 7919 + epoch);
        std::shuffle(perm.begin(), perm.end(), rng);
        return readFrame(frames[perm[index % n]]);
      };
      for (const auto& f : kittiFrames(kitti, classes.split("valid"))) {
        if (static_cast<int>(validation.size()) >= val_scans) break;
        validation.push_back(readFrame(f));
      }
      o.notes["data"] = "SemanticKITTI " + kitti;
    } else {
#ifdef PCL_SMAC_HAVE_SIM
      sim::SimulatorParams sp;
      sp.sensor = o.sensor;
      auto simulator = std::make_shared<sim::Simulator>(sp);
      source = [simulator](std::uint64_t index) {
        const auto s = simulator->scan(index + 1);
        return net::LabeledScan{s.cloud, s.labels};
      };
      tools::ProgressBar bar("validation scans", static_cast<std::size_t>(val_scans), "scan");
      for (int i = 0; i < val_scans; ++i) {
        const auto s = simulator->scan(kValidationSeedBase + i);
        validation.push_back(net::LabeledScan{s.cloud, s.labels});
        bar.advance();
      }
      bar.finish();
      o.notes["data"] = "simulator (train seeds 1.., validation seeds " + std::to_string(kValidationSeedBase) + "..)";
#else
      throw Error("this build has no simulator (pcl_smac_sim); pass --kitti ROOT");
#endif
    }

    net::Trainer trainer(o, classes, source, std::move(validation));
    if (resume) {
      if (!trainer.resume()) throw fileError(out + "/checkpoint.ckpt", "no checkpoint to resume from");
      std::fprintf(stderr, "resumed at step %d\n", trainer.step());
    } else if (trainer.resume()) {
      throw fileError(out, "already holds a checkpoint; pass --resume or choose another --out");
    }
    // On record once this invocation has written something (its first checkpoint, or the end
    // of a run that had nothing left to do), so a run that fails on its data leaves nothing.
    const int start_step = trainer.step();
    bool recorded = false;
    const auto record = [&] {
      if (!recorded) appendInvocation(out + "/invocations.txt", start_step, o.notes["command"]);
      recorded = true;
    };
    std::fprintf(stderr, "network: %s, %lld parameters; %d steps of %d x %d x %d crops\n", o.net.describe().c_str(),
                 static_cast<long long>(net::parameterCount(*trainer.network())), o.steps, o.batch, o.sensor.height,
                 o.crop_width ? o.crop_width : o.sensor.width);
    tools::ProgressBar bar("training", static_cast<std::size_t>(o.steps), "step");
    bar.advance(static_cast<std::size_t>(trainer.step()));
    net::TrainCallbacks cb;
    double ema = -1;
    cb.on_step = [&](int step, const net::LossRow& r) {
      ema = ema < 0 ? r.total : 0.95 * ema + 0.05 * r.total;
      char buf[96];
      std::snprintf(buf, sizeof buf, "loss %.3f lr %.4f", ema, r.lr);
      bar.setStatus(buf);
      bar.advance();
    };
    cb.on_validation = [&](int step, const PanopticResults& s, bool best) {
      std::fprintf(stderr, "\nstep %d validation: %s%s\n", step, formatScores(s).c_str(), best ? "  (best)" : "");
    };
    cb.on_checkpoint = [&](int, const std::string&) { record(); };
    trainer.run(cb);
    record();
    bar.finish();
    std::string run = out;
    while (run.size() > 1 && run.back() == '/') run.pop_back();
    net::writeTrainingPlot(out + "/curves.png", out + "/curves.svg", trainer.csvRows(),
                           std::filesystem::path(run).filename().string());
    std::printf("wrote %s/final.smac%s%s, %s/log.csv, %s/curves.png (.svg)\n", out.c_str(),
                std::filesystem::exists(out + "/final_ema.smac") ? (", " + out + "/final_ema.smac").c_str() : "",
                std::filesystem::exists(out + "/best.smac") ? (" and " + out + "/best.smac").c_str() : "", out.c_str(),
                out.c_str());
    if (!real_dir.empty()) {
      PanopticEvaluator evaluator(classes);
      const std::string model_path = out + (std::filesystem::exists(out + "/best.smac") ? "/best.smac" : "/final.smac");
      auto backend = std::make_shared<net::NetBackend>(net::readModel(model_path, classes.numClasses()), model_path);
      const PanopticPipeline pipeline(backend, classes, trainer.pipelineParams(), o.sensor);
      SemanticKittiDataset ds(real_dir);
      for (const int s : ds.sequences())
        for (const auto& name : ds.scanNames(s)) {
          if (!ds.hasLabels(s, name)) continue;
          const auto scan = readFrame({ds.scanPath(s, name), ds.labelPath(s, name)});
          evaluator.addScan(pipeline.segment(scan.cloud).labels, scan.labels);
        }
      std::printf("real frames (%s, %s): %s\n", real_dir.c_str(), model_path.c_str(),
                  formatScores(evaluator.results()).c_str());
    }
    return 0;
  });
}
