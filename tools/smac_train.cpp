// smac_train: trains the SMAC-Seg network (pcl_smac::net) on simulated HDL-64E scans drawn
// in memory, or on the train split of a SemanticKITTI directory, with periodic validation
// on held-out scans, a CSV log, atomic checkpoints (--resume continues exactly) and a PNG
// of the curves at the end.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include <boost/program_options.hpp>

#include "common/ego_speed_option.h"
#include "common/group_options.h"
#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/scene_option.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/read_file.h"
#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/net/net_backend.h"
#include "pcl_smac/net/distributed.h"
#include "pcl_smac/net/trainer.h"
#include "pcl_smac/net/model_io.h"
#include "pcl_smac/net/training_plot.h"
#include "train/training_sources.h"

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

std::string formatScores(const PanopticResults& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "PQ %.3f  PQ-th %.3f  PQ-st %.3f  mIoU %.3f", s.pq, s.pq_things, s.pq_stuff, s.miou);
  return buf;
}

// Joins the data-parallel group; a lost rank ends this process at once with the message.
std::shared_ptr<net::ProcessGroup> joinGroup(const tools::GroupOptions& g) {
  net::DistributedOptions d;
  d.rank = g.rank;
  d.world_size = g.world_size;
  d.url = g.url;
  d.bind_address = g.bind;
  d.timeout = std::chrono::milliseconds(static_cast<long long>(g.timeout_s * 1000));
  d.on_lost = [](int, const std::string& message) {
    std::fprintf(stderr, "\nsmac_train: error: %s\n", message.c_str());
    std::fflush(stderr);
    ::_exit(1);
  };
  std::fprintf(stderr, "rank %d of %d: joining %s\n", g.rank, g.world_size, g.url.c_str());
  return std::make_shared<net::ProcessGroup>(d);
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_train", [&]() {
    net::TrainOptions o;
    std::string out, kitti, preset, shape, sensor_name, scene_path, config_path, real_dir, init, precision;
    std::vector<std::string> finetune;
    int val_scans = 20, width = 0;
    double sim_share = 0.5, ego_speed_max = 0.0, laser_gain_jitter = 0.0;
    bool resume = false, randomize = true;
    po::options_description opts("Usage: smac_train --out DIR [--kitti ROOT] [options]");
    opts.add_options()("help,h", "show this help")
        ("out", po::value(&out), "run directory (checkpoint.ckpt, log.csv, best.smac, final.smac, curves.png, curves.svg)")
        ("kitti", po::value(&kitti), "train on the YAML's train split of this SemanticKITTI root (default: simulator)")
        ("finetune", po::value(&finetune)->multitoken(),
         "train on every labelled frame of these roots (SemanticKITTI, flat velodyne/labels), mixed with simulated scans")
        ("sim-share", po::value(&sim_share)->default_value(0.5), "with --finetune: share of training scans from the simulator")
        ("init", po::value(&init), "start from this model's weights and architecture (warm start, fine-tuning)")
        ("randomize", po::value(&randomize)->default_value(true),
         "domain randomisation of the simulated scans (sensor height, pitch, roll, laser jitter, drop, remission gain and gamma)")
        ("laser-gain-jitter", po::value(&laser_gain_jitter)->default_value(0.0),
         "with --randomize: each laser's remission gain of a fitted sensor * (1 +- this), per scan (0-0.9)")
        ("remission-dropout", po::value(&o.augment.remission_dropout)->default_value(0.0),
         "probability that a training scan's remission is replaced by its mean, so that the network also reads shape alone (0-1)")
        ("resume", po::bool_switch(&resume), "continue from DIR/checkpoint.ckpt (exactly)")
        ("steps", po::value(&o.steps)->default_value(4000), "optimisation steps")
        ("batch", po::value(&o.batch)->default_value(2), "crops per step (per process with --world-size)")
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
        ("precision", po::value(&precision)->default_value("float32"),
         "arithmetic of the training: float32, or float64 (to check that N processes train "
         "as one). Model files are float32 either way")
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
    tools::addSceneOption(opts, scene_path);
    tools::addEgoSpeedOption(opts, ego_speed_max);
    tools::GroupOptions group;
    tools::addGroupOptions(opts, group, true);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts);
    if (!vm) return 0;  // --help
    if (out.empty()) throw tools::UsageError{"need --out DIR"};
    tools::resolveGroupOptions(group, true);
    if (group.rank > 0) val_scans = 0;  // rank 0 validates
    for (const std::string* input : {&kitti, &real_dir})
      if (!input->empty() && samePath(out, *input))
        throw fileError(out, "the run directory must not be the dataset " + *input + " (it would write into it)");
    if (std::filesystem::exists(out) && !std::filesystem::is_directory(out))
      throw fileError(out, "exists and is not a directory; --out names the run directory");
    o.out_dir = out;
    if (!(laser_gain_jitter >= 0 && laser_gain_jitter <= 0.9))
      throw tools::UsageError{"--laser-gain-jitter must be in [0, 0.9], not " + std::to_string(laser_gain_jitter)};
    if (!(o.augment.remission_dropout >= 0 && o.augment.remission_dropout <= 1))
      throw tools::UsageError{"--remission-dropout is a probability in [0, 1], not " +
                              std::to_string(o.augment.remission_dropout)};
    if (precision == "float64")
      o.precision = torch::kDouble;
    else if (precision != "float32")
      throw tools::UsageError{"--precision is float32 or float64, not '" + precision + "'"};
    if (!(*vm)["bfs-radius"].defaulted()) o.bfs_radius_by_class.clear();  // one radius asked for
    o.net = net::NetConfig::preset(preset);
    if (width > 0) o.net.base_width = width;
    o.net.clsa_shape = net::parseNeighbourhoodShape(shape);
    std::optional<net::LoadedModel> initial;
    if (!init.empty()) {
      initial = net::readModel(init, ClassConfig::loadDefault().numClasses());
      o.net = initial->info.config;  // the architecture of the weights
      o.notes["init"] = init;
    }
    if (!kitti.empty() && !finetune.empty()) throw tools::UsageError{"--kitti and --finetune exclude each other"};
    o.sensor = SensorParams::fromNameOrFile(sensor_name);
    if (laser_gain_jitter > 0.0) {  // refused before anything is written
      if (!randomize) throw tools::UsageError{"--laser-gain-jitter is a domain randomisation; --randomize is off"};
      if (!kitti.empty())
        throw tools::UsageError{"--laser-gain-jitter jitters the simulator; --kitti trains on real frames only"};
      if (o.sensor.lasers.empty())
        throw tools::UsageError{"--laser-gain-jitter needs a fitted sensor (per-laser remission gains); " + sensor_name +
                                " has none"};
    }
    const ClassConfig classes = ClassConfig::loadDefault();
    {
      std::ostringstream cmd;
      for (int i = 0; i < argc; ++i) cmd << (i ? " " : "") << argv[i];
      o.notes["command"] = cmd.str();
    }

    net::ScanSource source;
    std::vector<net::LabeledScan> validation;
    sim::SimulatorParams sp;
    sp.sensor = o.sensor;
    sp.scene = tools::sceneFromOption(scene_path);
    sp.deskew = !o.sensor.lasers.empty();  // a fitted sensor is simulated like SemanticKITTI's deskewed scans
    if (tools::applyEgoSpeedOption(sp, ego_speed_max)) o.notes["ego_speed_max"] = std::to_string(ego_speed_max);
    if (!scene_path.empty()) {
      // Every knob of the run's scenes, kept with the run (the file named may change later).
      o.notes["scene"] = scene_path;
      std::filesystem::create_directories(out);
      sim::writeSceneFile((std::filesystem::path(out) / "scene.yaml").string(), sp.scene,
                          {"scene knobs of this run (smac_train --scene " + scene_path + ")"});
    }
    sim::DomainRandomization dr = randomize ? sim::DomainRandomization{} : sim::DomainRandomization::none();
    if (laser_gain_jitter > 0.0) {
      dr.laser_remission_gain = laser_gain_jitter;
      o.notes["laser_gain_jitter"] = std::to_string(laser_gain_jitter);
    }
    if (!kitti.empty()) {
      const auto frames = tools::splitFrames(kitti, classes.split("train"));
      if (frames.empty()) throw fileError(kitti, "no labelled scans in the train split sequences");
      source = tools::framesSource(frames, o.seed);
      for (const auto& f : tools::splitFrames(kitti, classes.split("valid"))) {
        if (static_cast<int>(validation.size()) >= val_scans) break;
        validation.push_back(tools::readLabelledScan(f));
      }
      o.notes["data"] = "SemanticKITTI " + kitti;
    } else {
      source = tools::simulatorSource(sp, dr);
      o.notes["data"] = "simulator (train seeds 1.., validation seeds " + std::to_string(kValidationSeedBase) + "..)" +
                        (randomize ? ", domain randomisation" : "");
      if (!finetune.empty()) {
        const auto frames = tools::labelledFrames(finetune);
        source = tools::mixedSource(tools::framesSource(frames, o.seed), source, sim_share, o.seed);
        std::string roots;
        for (const auto& r : finetune) roots += (roots.empty() ? "" : ", ") + r;
        o.notes["data"] += "; " + std::to_string(frames.size()) + " real frames of " + roots + " (simulated share " +
                           std::to_string(sim_share) + ")";
      }
      const sim::Simulator simulator(sp);
      tools::ProgressBar bar("validation scans", static_cast<std::size_t>(val_scans), "scan");
      for (int i = 0; i < val_scans; ++i) {
        const auto s = simulator.scan(kValidationSeedBase + i);
        validation.push_back(net::LabeledScan{s.cloud, s.labels});
        bar.advance();
      }
      bar.finish();
    }

    net::Trainer trainer(o, classes, source, std::move(validation));
    std::shared_ptr<net::ProcessGroup> process_group;
    if (group.world_size > 1) process_group = joinGroup(group);
    trainer.setProcessGroup(process_group);
    if (!trainer.writes()) {
      // Rank 0 reads the checkpoint; synchronizeGroup below hands its state to this rank.
    } else if (resume) {
      if (!trainer.resume()) throw fileError(out + "/checkpoint.ckpt", "no checkpoint to resume from");
      std::fprintf(stderr, "resumed at step %d\n", trainer.step());
    } else if (trainer.resume()) {
      throw fileError(out, "already holds a checkpoint; pass --resume or choose another --out");
    } else if (initial) {
      net::copyWeights(initial->net, trainer.network());
    }
    trainer.synchronizeGroup();
    // On record once this invocation has written something (its first checkpoint, or the end
    // of a run that had nothing left to do), so a run that fails on its data leaves nothing.
    const int start_step = trainer.step();
    bool recorded = false;
    const auto record = [&] {
      if (!recorded && trainer.writes()) appendInvocation(out + "/invocations.txt", start_step, o.notes["command"]);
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
    if (process_group) process_group->finish();
    if (!trainer.writes()) {
      std::printf("rank %d of %d: trained to step %d; rank 0 wrote the run\n", group.rank, group.world_size,
                  trainer.step());
      return 0;
    }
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
      for (const ScanFile& f : tools::labelledFrames({real_dir})) {
        const auto scan = tools::readLabelledScan(f);
        evaluator.addScan(pipeline.segment(scan.cloud).labels, scan.labels);
      }
      std::printf("real frames (%s, %s): %s\n", real_dir.c_str(), model_path.c_str(),
                  formatScores(evaluator.results()).c_str());
    }
    return 0;
  });
}
