// The bad-input matrix (issue 7): every command-line tool against every kind of bad input
// a sensor pipeline produces. Each case must give a clear message (naming the file or the
// option), a non-zero exit without a crash or sanitizer report, leave the inputs untouched
// and leave no output file (or temporary) behind. The table of cases and outcomes is in
// docs/hardening.md. A tool that is not built in this tree is skipped, naming it.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pcl_smac/core/io/formats.h"
#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using pcl_smac_test::ScratchDir;

namespace {

enum class Case {
  MissingFile,
  EmptyFile,
  TruncatedFile,
  WrongLengthLabels,
  NanInfCoordinates,
  TenMillionPoints,
  UnknownOption,
  UnwritableOutputDir,
  OutputEqualsInput,
  FullDisk,
};

const std::vector<Case> kAllCases = {Case::MissingFile,        Case::EmptyFile,         Case::TruncatedFile,
                                     Case::WrongLengthLabels,  Case::NanInfCoordinates, Case::TenMillionPoints,
                                     Case::UnknownOption,      Case::UnwritableOutputDir, Case::OutputEqualsInput,
                                     Case::FullDisk};

std::string caseName(Case c) {
  switch (c) {
    case Case::MissingFile: return "MissingFile";
    case Case::EmptyFile: return "EmptyFile";
    case Case::TruncatedFile: return "TruncatedFile";
    case Case::WrongLengthLabels: return "WrongLengthLabels";
    case Case::NanInfCoordinates: return "NanInfCoordinates";
    case Case::TenMillionPoints: return "TenMillionPoints";
    case Case::UnknownOption: return "UnknownOption";
    case Case::UnwritableOutputDir: return "UnwritableOutputDir";
    case Case::OutputEqualsInput: return "OutputEqualsInput";
    case Case::FullDisk: return "FullDisk";
  }
  return "?";
}

/// Input files shared by all cases of one test process, written once.
class Inputs {
 public:
  static const Inputs& get() {
    static const Inputs inputs;
    return inputs;
  }
  std::string file(const std::string& name) const { return (dir_.path() / name).string(); }
  /// A 10-million-point scan (160 MB), written on first use only.
  const std::string& tenMillionPoints() const {
    if (big_.empty()) {
      big_ = file("big_10m.bin");
      pcl_smac::Cloud c;
      c.resize(10'000'000);
      std::mt19937 rng(3);
      std::uniform_real_distribution<float> u(-50.0f, 50.0f);
      for (auto& p : c) {
        p.x = u(rng);
        p.y = u(rng);
        p.z = u(rng) * 0.05f;
        p.intensity = 0.3f;
      }
      pcl_smac::writeBin(big_, c);
    }
    return big_;
  }
  /// Every input file, for the "inputs untouched" check.
  std::vector<std::string> all() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_.path()))
      if (e.is_regular_file()) out.push_back(e.path().string());
    return out;
  }

 private:
  Inputs() {
    pcl_smac::Cloud good;
    for (int i = 0; i < 500; ++i) good.push_back(pcl_smac_test::polarPoint(5 + i % 40, i * 0.7, -20 + (i % 23)));
    pcl_smac::writeBin(file("good.bin"), good);
    pcl_smac::writePcd(file("good.pcd"), good);
    std::vector<std::uint32_t> labels(good.size());
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = i % 3 ? 40 : (10u | (1u + i % 5) << 16);
    pcl_smac::writeLabels(file("good.label"), labels);
    std::ofstream(file("empty.bin"), std::ios::binary);
    std::ofstream(file("empty.pcd"), std::ios::binary);
    std::ofstream(file("empty.label"), std::ios::binary);
    copyPrefix(file("good.bin"), file("truncated.bin"), 500 * 16 - 7);
    copyPrefix(file("good.pcd"), file("truncated.pcd"), fs::file_size(file("good.pcd")) / 2);
    pcl_smac::writeLabels(file("short.label"), std::vector<std::uint32_t>(labels.begin(), labels.begin() + 123));
    pcl_smac::Cloud bad = good;
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 500; i += 5) {
      bad[i].x = i % 2 ? nan : inf;
      bad[i + 1].z = -inf;
      bad[i + 2].intensity = nan;
    }
    bad[3].x = bad[3].y = bad[3].z = 0.0f;  // the origin
    pcl_smac::writeBin(file("naninf.bin"), bad);
    pcl_smac::writePcd(file("naninf.pcd"), bad);
    // Coloured clouds for smac_screenshot (what smac_segment --color writes).
    const auto coloured = [](const pcl_smac::Cloud& c) {
      pcl::PointCloud<pcl::PointXYZRGBL> out;
      for (const auto& p : c) {
        pcl::PointXYZRGBL q;
        q.x = p.x, q.y = p.y, q.z = p.z;
        q.r = 200, q.g = 100, q.b = 50, q.label = 40;
        out.push_back(q);
      }
      return out;
    };
    pcl_smac::writePcd(file("good_color.pcd"), coloured(good));
    pcl_smac::writePcd(file("naninf_color.pcd"), coloured(bad));
    copyPrefix(file("good.label"), file("truncated.label"), 500 * 4 - 3);
    fs::create_directories(dir_.path() / "named_like_output");
    fs::copy_file(file("good.label"), file("named_like_output/scores.txt"));
    // Sensor files for the simulator: good, empty, truncated, NaN field of view.
    std::ofstream(file("vlp16.yaml")) << "base: vlp16\nname: vlp16\n";
    std::ofstream(file("empty.yaml"));
    std::ofstream(file("truncated.yaml")) << "base: vlp16\nbeam_elevations_deg: [15.0, 13.0,";
    std::ofstream(file("naninf.yaml")) << "base: vlp16\nfov_up_deg: .nan\nfov_down_deg: -.inf\n";
    // SemanticKITTI roots (sequences/00/velodyne, labels), one per kind of bad scan.
    makeDataset("ds_good", file("good.bin"), file("good.label"));
    makeDataset("ds_empty", file("good.bin"), file("empty.label"));
    makeDataset("ds_truncated", file("truncated.bin"), file("good.label"));
    makeDataset("ds_short", file("good.bin"), file("short.label"));
    makeDataset("ds_naninf", file("naninf.bin"), file("good.label"));
  }
  void makeDataset(const std::string& name, const std::string& scan, const std::string& labels) const {
    const fs::path root = dir_.path() / name / "sequences" / "00";
    fs::create_directories(root / "velodyne");
    fs::create_directories(root / "labels");
    fs::copy_file(scan, root / "velodyne" / "000000.bin");
    fs::copy_file(labels, root / "labels" / "000000.label");
  }

 public:
  /// A dataset root whose one scan is the 10-million-point cloud (a hard link to it).
  std::string bigDataset() const {
    const fs::path root = dir_.path() / "ds_big";
    if (!fs::exists(root)) {
      fs::create_directories(root / "sequences" / "00" / "velodyne");
      fs::create_directories(root / "sequences" / "00" / "labels");
      fs::create_hard_link(tenMillionPoints(), root / "sequences" / "00" / "velodyne" / "000000.bin");
      std::ofstream(root / "sequences" / "00" / "labels" / "000000.label");
    }
    return root.string();
  }
  /// A label file of 10 million points (40 MB, sparse: all unlabeled).
  std::string tenMillionLabels() const {
    const std::string path = file("big_10m.label");
    if (!fs::exists(path)) {
      std::ofstream(path, std::ios::binary);
      fs::resize_file(path, 10'000'000ull * 4);
    }
    return path;
  }
  std::string goodScanInDataset() const { return file("ds_good/sequences/00/velodyne/000000.bin"); }

  /// A tiny model (HDL-64E, width 4) from a one-step smac_train run, made on first use;
  /// "" when smac_train is not built. Also writes empty.smac, truncated.smac and a data
  /// directory (PCL_SMAC_DATA_DIR) whose shipped model it is, for the facade examples.
  const std::string& model() const {
    if (!model_made_) {
      model_made_ = true;
      const std::string train = std::string(PCL_SMAC_TOOLS_DIR) + "/smac_train";
      if (!fs::exists(train)) return model_;
      const auto r = pcl_smac_test::runTool(
          train, {"--out", file("train_run"), "--steps", "1", "--batch", "1", "--crop", "64", "--width", "4",
                  "--threads", "1", "--val-scans", "0", "--warmup", "0", "--validate-every", "0"});
      if (r.exit_code != 0 || !fs::exists(file("train_run/final.smac"))) {
        std::printf("could not make the test model:\n%s\n", r.output.c_str());
        return model_;
      }
      model_ = file("model.smac");
      fs::copy_file(file("train_run/final.smac"), model_);
      copyPrefix(model_, file("truncated.smac"), fs::file_size(model_) / 2);
      std::ofstream(file("empty.smac"), std::ios::binary);
      const fs::path data = dir_.path() / "datadir";
      fs::create_directories(data / "models");
      fs::create_directories(data / "sensors");
      const fs::path source = fs::path(PCL_SMAC_SOURCE_DIR) / "data";
      fs::copy_file(source / "semantic-kitti.yaml", data / "semantic-kitti.yaml");
      for (const auto& e : fs::directory_iterator(source / "sensors")) fs::copy_file(e.path(), data / "sensors" / e.path().filename());
      fs::copy_file(model_, data / "models" / "default.smac");
    }
    return model_;
  }
  /// Shell prefix that makes the facade examples use model() as the shipped model.
  std::string dataDirPrefix() const {
    return "PCL_SMAC_DATA_DIR=" + pcl_smac_test::shellQuote(file("datadir")) + " ";
  }

 private:
  static void copyPrefix(const std::string& from, const std::string& to, std::size_t n) {
    std::ifstream in(from, std::ios::binary);
    std::string bytes(n, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(n));
    std::ofstream(to, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(n));
  }
  ScratchDir dir_;
  mutable std::string big_;
  mutable std::string model_;
  mutable bool model_made_ = false;
};

/// One run of a tool: its arguments, an optional shell prefix, and what the message must
/// contain (each entry is a list of alternatives, matched case-insensitively).
struct Invocation {
  std::vector<std::string> args;
  std::string prefix;
  std::vector<std::vector<std::string>> message;
  /// NaN / Inf points are valid in PCL clouds (organised scans, is_dense = false): a tool
  /// may handle them (exit 0, output written) instead of refusing.
  bool may_succeed = false;
  /// What the output must contain when the tool handled the input (exit 0).
  std::vector<std::vector<std::string>> success_message = {};
  /// Complete files a failed run may leave (e.g. smac_simulate's resumable manifest).
  std::vector<std::string> may_remain = {};
  /// False for tools that only print (a handled input then writes nothing).
  bool writes_output = true;
};

/// How a tool is run for each case; std::nullopt marks a case that does not apply, with
/// the reason in `why`.
struct ToolSpec {
  std::string name;
  std::string subdir;  ///< relative to tools/: "", "benchmarks" or "../examples"
  std::function<std::optional<Invocation>(Case, const Inputs&, const std::string& out_dir, std::string& why)> make;
};

/// A path a tool cannot create files in: a read-only directory for ordinary users; root
/// writes through permission bits, so there /proc (no regular files can be created).
std::string unwritableDirectory(const ScratchDir& scratch) {
  if (::geteuid() == 0) return "/proc";
  const std::string d = scratch.file("readonly");
  fs::create_directories(d);
  fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec);
  return d;
}

// --- the tools -----------------------------------------------------------------------

std::optional<Invocation> smacProject(Case c, const Inputs& in, const std::string& out, std::string& why) {
  const std::string png = out + "/out.png";
  const std::string good = in.file("good.bin"), labels = in.file("good.label");
  switch (c) {
    case Case::MissingFile:
      return Invocation{{in.file("no_such_scan.bin"), png}, "", {{"no_such_scan.bin"}, {"not found"}}};
    case Case::EmptyFile:
      // An empty .bin is a valid scan of 0 points; an empty PCD is not a PCD file.
      return Invocation{{in.file("empty.pcd"), png}, "", {{"empty.pcd"}}};
    case Case::TruncatedFile:
      return Invocation{{in.file("truncated.bin"), png}, "", {{"truncated.bin"}, {"multiple of 16"}}};
    case Case::WrongLengthLabels:
      return Invocation{{good, png, "--labels", in.file("short.label")}, "",
                        {{"short.label"}, {"123 labels"}, {"500 points"}}};
    case Case::NanInfCoordinates:
      return Invocation{{in.file("naninf.bin"), png}, "", {{"naninf.bin"}}, true, {{"201 skipped"}}};
    case Case::TenMillionPoints:
      return Invocation{{in.tenMillionPoints(), png}, "", {{"big_10m.bin"}, {"10000000 points"}, {"limit"}}};
    case Case::UnknownOption:
      return Invocation{{good, png, "--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
    case Case::UnwritableOutputDir:
      return std::nullopt;  // filled in by the test (needs its scratch directory)
    case Case::OutputEqualsInput:
      return Invocation{{good, good, "--labels", labels}, "", {{"good.bin"}, {"overwrite"}}};
    case Case::FullDisk:
      return Invocation{{good, png, "--labels", labels}, "ulimit -f 1;", {{"out.png"}, {"disk full", "too large"}}};
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacSimulate(Case c, const Inputs& in, const std::string& out, std::string& why) {
  const std::string root = out + "/dataset";
  auto run = [&](const std::string& sensor) {
    return std::vector<std::string>{"--out", root, "--scans", "1", "--threads", "1", "--sensor", sensor};
  };
  switch (c) {
    case Case::MissingFile:
      return Invocation{run(in.file("no_such_sensor.yaml")), "", {{"no_such_sensor.yaml"}}};
    case Case::EmptyFile:
      return Invocation{run(in.file("empty.yaml")), "", {{"empty.yaml"}, {"mapping"}}};
    case Case::TruncatedFile:
      return Invocation{run(in.file("truncated.yaml")), "", {{"truncated.yaml"}, {"yaml"}}};
    case Case::NanInfCoordinates:
      // The simulator reads no cloud; its geometry input is the sensor file.
      return Invocation{run(in.file("naninf.yaml")), "", {{"naninf.yaml"}, {"field of view"}}};
    case Case::UnknownOption:
      return Invocation{{"--out", root, "--scans", "1", "--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
    case Case::UnwritableOutputDir: return std::nullopt;
    case Case::OutputEqualsInput:
      // --out naming the sensor file: a dataset root cannot be created over it.
      return Invocation{{"--out", in.file("vlp16.yaml"), "--scans", "1", "--sensor", in.file("vlp16.yaml")}, "",
                        {{"vlp16.yaml"}}};
    case Case::FullDisk: {
      Invocation inv{run(in.file("vlp16.yaml")), "ulimit -f 1;", {{root}, {"too large", "disk full"}}};
      inv.may_remain = {"simulation.yaml"};  // the (complete) manifest a resumed run checks
      return inv;
    }
    case Case::WrongLengthLabels: why = "reads no labels"; return std::nullopt;
    case Case::TenMillionPoints: why = "reads no cloud (it writes them)"; return std::nullopt;
  }
  return std::nullopt;
}

// The cases that hand a tool a bad SemanticKITTI dataset directory (smac_sim_report and
// smac_infer read datasets the same way): the same inputs and the same expected messages.
// `run` builds the tool's arguments for a dataset root.
template <class Run>
Invocation badDatasetCase(Case c, const Inputs& in, const Run& run) {
  switch (c) {
    case Case::EmptyFile: return Invocation{run(in.file("ds_empty")), "", {{"000000.label"}, {"0 labels"}}};
    case Case::TruncatedFile:
      return Invocation{run(in.file("ds_truncated")), "", {{"000000.bin"}, {"multiple of 16"}}};
    case Case::WrongLengthLabels:
      return Invocation{run(in.file("ds_short")), "", {{"000000.label"}, {"123 labels"}}};
    case Case::TenMillionPoints: return Invocation{run(in.bigDataset()), "", {{"000000.bin"}, {"limit"}}};
    case Case::MissingFile:
    default:  // only the five cases above and MissingFile come here
      return Invocation{run(in.file("no_such_dataset")), "", {{"no_such_dataset"}}};
  }
}

std::optional<Invocation> smacSimReport(Case c, const Inputs& in, const std::string& out, std::string& why) {
  const std::string report = out + "/report.md";
  auto run = [&](const std::string& real) {
    return std::vector<std::string>{"--real", real, "--scans", "1", "--threads", "1", "--sensor", "vlp16", "--out", report};
  };
  switch (c) {
    case Case::MissingFile:
    case Case::EmptyFile:
    case Case::TruncatedFile:
    case Case::WrongLengthLabels:
    case Case::TenMillionPoints:
      return badDatasetCase(c, in, run);
    case Case::NanInfCoordinates:
      // Handled: the 200 points with a NaN / Inf coordinate or remission count as points
      // but add no range or remission (no "nan" in the report).
      return Invocation{run(in.file("ds_naninf")), "", {{"000000.bin"}}, true, {{"500 (500-500)"}}};
    case Case::UnknownOption:
      return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
    case Case::UnwritableOutputDir: return std::nullopt;
    case Case::OutputEqualsInput: {
      std::vector<std::string> args = run(in.file("ds_good"));
      args.back() = in.goodScanInDataset();
      return Invocation{args, "", {{"000000.bin"}, {"overwrite"}}};
    }
    case Case::FullDisk:
      return Invocation{run(in.file("ds_good")), "ulimit -f 1;", {{"report.md"}, {"too large", "disk full"}}};
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacEvaluate(Case c, const Inputs& in, const std::string& out, std::string& why) {
  const std::string scores = out + "/scores";
  auto run = [&](const std::string& gt, const std::string& pred) {
    return std::vector<std::string>{"--gt", gt, "--pred", pred, "--output", scores, "--threads", "1"};
  };
  const std::string good = in.file("good.label");
  switch (c) {
    case Case::MissingFile:
      return Invocation{run(in.file("no_such.label"), good), "", {{"no_such.label"}, {"not found"}}};
    case Case::EmptyFile:
      return Invocation{run(in.file("empty.label"), good), "", {{"empty.label"}}};
    case Case::TruncatedFile:
      return Invocation{run(good, in.file("truncated.label")), "", {{"truncated.label"}, {"multiple of 4"}}};
    case Case::WrongLengthLabels:
      return Invocation{run(good, in.file("short.label")), "", {{"short.label"}, {"123"}}};
    case Case::NanInfCoordinates: why = "reads labels only, no coordinates"; return std::nullopt;
    case Case::TenMillionPoints:
      return Invocation{run(in.tenMillionLabels(), good), "", {{"big_10m.label"}, {"limit"}}};
    case Case::UnknownOption:
      return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
    case Case::UnwritableOutputDir: return std::nullopt;
    case Case::OutputEqualsInput: {
      // The ground truth is named scores.txt in the --output directory.
      const std::string gt = in.file("named_like_output/scores.txt");
      std::vector<std::string> args = run(gt, good);
      args[5] = in.file("named_like_output");
      return Invocation{args, "", {{"scores.txt"}, {"overwrite"}}};
    }
    case Case::FullDisk:
      return Invocation{run(good, good), "ulimit -f 1;", {{"scores"}, {"too large", "disk full"}}};
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacSegment(Case c, const Inputs& in, const std::string& out, std::string& why) {
  // The ground-truth oracle stands in for the network: the cases are about the inputs.
  const std::string pcd = out + "/out.pcd";
  const std::string good = in.file("good.bin"), labels = in.file("good.label");
  auto run = [&](const std::string& scan, const std::string& lab) {
    return std::vector<std::string>{scan, pcd, "--oracle", "--labels", lab, "--sensor", "hdl64", "--threads", "1"};
  };
  switch (c) {
    case Case::MissingFile:
      return Invocation{run(in.file("no_such_scan.bin"), labels), "", {{"no_such_scan.bin"}, {"not found"}}};
    case Case::EmptyFile:
      return Invocation{run(in.file("empty.pcd"), labels), "", {{"empty.pcd"}}};
    case Case::TruncatedFile:
      return Invocation{run(in.file("truncated.bin"), labels), "", {{"truncated.bin"}, {"multiple of 16"}}};
    case Case::WrongLengthLabels:
      return Invocation{run(good, in.file("short.label")), "", {{"short.label"}, {"123 labels"}}};
    case Case::NanInfCoordinates:
      return Invocation{run(in.file("naninf.bin"), labels), "", {{"naninf.bin"}}, true, {{"500 points"}}};
    case Case::TenMillionPoints:
      return Invocation{run(in.tenMillionPoints(), labels), "", {{"big_10m.bin"}, {"limit"}}};
    case Case::UnknownOption:
      return Invocation{{good, pcd, "--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
    case Case::UnwritableOutputDir: return std::nullopt;
    case Case::OutputEqualsInput: {
      std::vector<std::string> args = run(good, labels);
      args[1] = good;
      return Invocation{args, "", {{"good.bin"}, {"overwrite"}}};
    }
    case Case::FullDisk:
      return Invocation{run(good, labels), "ulimit -f 1;", {{"out.pcd"}, {"disk full", "too large", "write"}}};
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacInfer(Case c, const Inputs& in, const std::string& out, std::string& why) {
  const std::string pred = out + "/pred";
  auto run = [&](const std::string& dataset) {
    return std::vector<std::string>{"--dataset", dataset, "--output", pred, "--oracle", "--sensor", "hdl64", "--threads", "1"};
  };
  switch (c) {
    case Case::MissingFile:
    case Case::EmptyFile:
    case Case::TruncatedFile:
    case Case::WrongLengthLabels:
    case Case::TenMillionPoints:
      return badDatasetCase(c, in, run);
    case Case::NanInfCoordinates:
      return Invocation{run(in.file("ds_naninf")), "", {{"000000.bin"}}, true, {{"segmented 1 scans"}}};
    case Case::UnknownOption:
      return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
    case Case::UnwritableOutputDir: return std::nullopt;
    case Case::OutputEqualsInput: {
      std::vector<std::string> args = run(in.file("ds_good"));
      args[3] = in.file("ds_good");
      return Invocation{args, "", {{"ds_good"}, {"must not be the dataset"}}};
    }
    case Case::FullDisk:
      return Invocation{run(in.file("ds_good")), "ulimit -f 1;", {{"000000.label"}, {"too large", "disk full"}}};
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacTrain(Case c, const Inputs& in, const std::string& out, std::string& why) {
  // Training on a SemanticKITTI-layout root, one step of a width-4 network on 64-column crops.
  auto run = [&](const std::string& root) {
    return std::vector<std::string>{"--kitti", root, "--out", out + "/run", "--steps", "1", "--batch", "1",
                                    "--crop", "64", "--width", "4", "--threads", "1", "--val-scans", "0",
                                    "--warmup", "0", "--validate-every", "0", "--checkpoint-every", "1",
                                    "--log-every", "1"};
  };
  switch (c) {
    case Case::MissingFile: return Invocation{run(in.file("no_such_dataset")), "", {{"no_such_dataset"}}};
    case Case::EmptyFile: return Invocation{run(in.file("ds_empty")), "", {{"000000.label"}, {"0 labels"}}};
    case Case::TruncatedFile:
      return Invocation{run(in.file("ds_truncated")), "", {{"000000.bin"}, {"multiple of 16"}}};
    case Case::WrongLengthLabels:
      return Invocation{run(in.file("ds_short")), "", {{"000000.label"}, {"123 labels"}}};
    case Case::NanInfCoordinates:
      // The projection skips the NaN / Inf points; training goes on with the others.
      return Invocation{run(in.file("ds_naninf")), "", {{"000000.bin"}}, true, {{"final.smac"}}};
    case Case::TenMillionPoints: return Invocation{run(in.bigDataset()), "", {{"000000.bin"}, {"limit"}}};
    case Case::UnknownOption:
      return Invocation{{"--out", out + "/run", "--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
    case Case::UnwritableOutputDir: return std::nullopt;
    case Case::OutputEqualsInput: {
      std::vector<std::string> args = run(in.file("ds_good"));
      args[3] = in.file("ds_good");
      return Invocation{args, "", {{"ds_good"}, {"must not be the dataset"}}};
    }
    case Case::FullDisk: {
      Invocation inv{run(in.file("ds_good")), "ulimit -f 1;", {{"/run/"}, {"too large", "disk full"}}};
      inv.may_remain = {"log.csv"};  // the (complete) log of the step done; the checkpoint failed
      return inv;
    }
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacScoreModel(Case c, const Inputs& in, const std::string&, std::string& why) {
  if (c == Case::UnknownOption) return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
  if (c == Case::UnwritableOutputDir || c == Case::OutputEqualsInput || c == Case::FullDisk) {
    why = "writes no file (prints the scores)";
    return std::nullopt;
  }
  const std::string model = in.model();
  if (model.empty()) {
    why = "needs a model file, made with smac_train, which is not built";
    return std::nullopt;
  }
  auto run = [&](const std::string& m, const std::string& root) {
    return std::vector<std::string>{m, "--kitti", root, "--threads", "1"};
  };
  const std::string good = in.file("ds_good");
  switch (c) {
    case Case::MissingFile: return Invocation{run(in.file("no_such.smac"), good), "", {{"no_such.smac"}, {"cannot open"}}};
    case Case::EmptyFile: return Invocation{run(in.file("empty.smac"), good), "", {{"empty.smac"}, {"empty model file"}}};
    case Case::TruncatedFile:
      return Invocation{run(in.file("truncated.smac"), good), "", {{"truncated.smac"}, {"truncated"}}};
    case Case::WrongLengthLabels:
      return Invocation{run(model, in.file("ds_short")), "", {{"000000.label"}, {"123 labels"}}};
    case Case::NanInfCoordinates: {
      Invocation inv{run(model, in.file("ds_naninf")), "", {{"000000.bin"}}, true, {{"1 scans  PQ"}}};
      inv.writes_output = false;
      return inv;
    }
    case Case::TenMillionPoints: return Invocation{run(model, in.bigDataset()), "", {{"000000.bin"}, {"limit"}}};
    default: break;
  }
  why = "unknown case";
  return std::nullopt;
}

// A tool that reads a model file and writes one: `args(input, output)` is its command line with
// `input` the model file under test; `written` names the output file.
using ModelArgs = std::function<std::vector<std::string>(const std::string& input, const std::string& output)>;
std::optional<Invocation> modelToModelTool(Case c, const Inputs& in, const std::string& written, const ModelArgs& args,
                                           std::string& why) {
  if (c == Case::UnknownOption) return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
  if (c == Case::WrongLengthLabels || c == Case::NanInfCoordinates || c == Case::TenMillionPoints) {
    why = "reads model files only (no scan, no labels)";
    return std::nullopt;
  }
  const std::string model = in.model();
  if (model.empty()) {
    why = "needs a model file, made with smac_train, which is not built";
    return std::nullopt;
  }
  const std::string name = written.substr(written.find_last_of('/') + 1);
  switch (c) {
    case Case::MissingFile: return Invocation{args(in.file("no_such.smac"), written), "", {{"no_such.smac"}, {"cannot open"}}};
    case Case::EmptyFile: return Invocation{args(in.file("empty.smac"), written), "", {{"empty.smac"}, {"empty model file"}}};
    case Case::TruncatedFile:
      return Invocation{args(in.file("truncated.smac"), written), "", {{"truncated.smac"}, {"truncated"}}};
    case Case::UnwritableOutputDir: return std::nullopt;  // filled in by the test from FullDisk
    case Case::OutputEqualsInput: return Invocation{args(model, model), "", {{"overwrite"}}};
    case Case::FullDisk: return Invocation{args(model, written), "ulimit -f 1; ", {{name}, {"disk full", "too large"}}};
    default: break;
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacModelInfo(Case c, const Inputs& in, const std::string& out, std::string& why) {
  const auto restamp = [](const std::string& m, const std::string& o) {
    return std::vector<std::string>{m, "--sensor", "hdl64-spec", "--out", o};
  };
  return modelToModelTool(c, in, out + "/copy.smac", restamp, why);
}

std::optional<Invocation> smacAverageModels(Case c, const Inputs& in, const std::string& out, std::string& why) {
  const std::string model = in.model();
  const auto average = [model](const std::string& m, const std::string& o) {
    return std::vector<std::string>{model, m, "--out", o};
  };
  return modelToModelTool(c, in, out + "/soup.smac", average, why);
}

std::optional<Invocation> smacPseudoLabel(Case c, const Inputs& in, const std::string& out, std::string& why) {
  if (c == Case::UnknownOption) return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
  if (c == Case::WrongLengthLabels) {
    why = "reads no labels of its inputs (it writes labels)";
    return std::nullopt;
  }
  const std::string model = in.model();
  if (model.empty()) {
    why = "needs a model file, made with smac_train, which is not built";
    return std::nullopt;
  }
  const std::string pseudo = out + "/pseudo";
  const auto run = [&](const std::string& m, const std::string& root, const std::string& o) {
    return std::vector<std::string>{m, "--scans", root, "--out", o, "--threads", "1"};
  };
  const std::string good = in.file("ds_good");
  switch (c) {
    case Case::MissingFile: return Invocation{run(in.file("no_such.smac"), good, pseudo), "", {{"no_such.smac"}, {"cannot open"}}};
    case Case::EmptyFile: return Invocation{run(in.file("empty.smac"), good, pseudo), "", {{"empty.smac"}, {"empty model file"}}};
    case Case::TruncatedFile:
      return Invocation{run(in.file("truncated.smac"), good, pseudo), "", {{"truncated.smac"}, {"truncated"}}};
    case Case::NanInfCoordinates:
      return Invocation{run(model, in.file("ds_naninf"), pseudo), "", {{"000000.bin"}}, true, {{"wrote 1 pseudo-labelled scans"}}};
    case Case::TenMillionPoints: return Invocation{run(model, in.bigDataset(), pseudo), "", {{"000000.bin"}, {"limit"}}};
    case Case::UnwritableOutputDir: return std::nullopt;  // filled in by the test from FullDisk
    case Case::OutputEqualsInput: return Invocation{run(model, good, good), "", {{"ds_good"}, {"input root"}}};
    case Case::FullDisk:
      return Invocation{run(model, good, pseudo), "ulimit -f 1; ", {{"000000.bin"}, {"disk full", "too large"}}};
    default: break;
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacAdaptBn(Case c, const Inputs& in, const std::string& out, std::string& why) {
  if (c == Case::UnknownOption) return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
  if (c == Case::WrongLengthLabels) {
    why = "reads no labels (the scans are unlabelled)";
    return std::nullopt;
  }
  const std::string model = in.model();
  if (model.empty()) {
    why = "needs a model file, made with smac_train, which is not built";
    return std::nullopt;
  }
  const std::string written = out + "/adapted.smac";
  const std::string good = in.file("ds_good");
  const auto run = [&](const std::string& m, const std::string& scans, const std::string& o) {
    return std::vector<std::string>{m, "--scans", scans, "--out", o, "--threads", "1"};
  };
  switch (c) {
    case Case::MissingFile: return Invocation{run(in.file("no_such.smac"), good, written), "", {{"no_such.smac"}, {"cannot open"}}};
    case Case::EmptyFile: return Invocation{run(in.file("empty.smac"), good, written), "", {{"empty.smac"}, {"empty model file"}}};
    case Case::TruncatedFile:
      return Invocation{run(in.file("truncated.smac"), good, written), "", {{"truncated.smac"}, {"truncated"}}};
    case Case::NanInfCoordinates:
      return Invocation{run(model, in.file("ds_naninf"), written), "", {{"000000.bin"}}, true, {{"re-estimated on 1 scans"}}};
    case Case::TenMillionPoints: return Invocation{run(model, in.bigDataset(), written), "", {{"000000.bin"}, {"limit"}}};
    case Case::UnwritableOutputDir: return std::nullopt;  // filled in by the test from FullDisk
    case Case::OutputEqualsInput: return Invocation{run(model, good, model), "", {{"overwrite"}}};
    case Case::FullDisk:
      return Invocation{run(model, good, written), "ulimit -f 1; ", {{"adapted.smac"}, {"disk full", "too large"}}};
    default: break;
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacAdaptPrior(Case c, const Inputs& in, const std::string& out, std::string& why) {
  if (c == Case::UnknownOption) return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"usage"}}};
  const std::string model = in.model();
  if (model.empty()) {
    why = "needs a model file, made with smac_train, which is not built";
    return std::nullopt;
  }
  const std::string written = out + "/prior.smac";
  const std::string good = in.file("ds_good");
  const auto run = [&](const std::string& m, const std::string& source, const std::string& target, const std::string& o) {
    return std::vector<std::string>{m, "--source", source, "--scans", target, "--out", o, "--threads", "1"};
  };
  switch (c) {
    case Case::MissingFile:
      return Invocation{run(in.file("no_such.smac"), good, good, written), "", {{"no_such.smac"}, {"cannot open"}}};
    case Case::EmptyFile:
      return Invocation{run(in.file("empty.smac"), good, good, written), "", {{"empty.smac"}, {"empty model file"}}};
    case Case::TruncatedFile:
      return Invocation{run(in.file("truncated.smac"), good, good, written), "", {{"truncated.smac"}, {"truncated"}}};
    case Case::WrongLengthLabels:
      return Invocation{run(model, in.file("ds_short"), good, written), "", {{"000000.label"}}};
    case Case::NanInfCoordinates:
      return Invocation{run(model, good, in.file("ds_naninf"), written), "", {{"000000.bin"}}, true, {{"wrote"}}};
    case Case::TenMillionPoints:
      return Invocation{run(model, good, in.bigDataset(), written), "", {{"000000.bin"}, {"limit"}}};
    case Case::UnwritableOutputDir: return std::nullopt;  // filled in by the test from FullDisk
    case Case::OutputEqualsInput: return Invocation{run(model, good, good, model), "", {{"overwrite"}}};
    case Case::FullDisk:
      return Invocation{run(model, good, good, written), "ulimit -f 1; ", {{"prior.smac"}, {"disk full", "too large"}}};
    default: break;
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> benchNetwork(Case c, const Inputs& in, const std::string&, std::string& why) {
  // Its one user file is the model (--model=PATH), read when the cpu pipeline benchmark starts.
  const auto with = [&](const std::string& model) {
    return std::vector<std::string>{"--model=" + model, "--runs=1", "--benchmark_filter=pipeline/cpu"};
  };
  switch (c) {
    case Case::UnknownOption: return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"unrecognized"}}};
    case Case::MissingFile: return Invocation{with(in.file("no_such.smac")), "", {{"no_such.smac"}, {"cannot open"}}};
    case Case::EmptyFile:
    case Case::TruncatedFile:
      if (in.model().empty()) {
        why = "needs a model file, made with smac_train, which is not built";
        return std::nullopt;
      }
      if (c == Case::EmptyFile) return Invocation{with(in.file("empty.smac")), "", {{"empty.smac"}, {"empty model file"}}};
      return Invocation{with(in.file("truncated.smac")), "", {{"truncated.smac"}, {"truncated"}}};
    default: break;
  }
  why = "reads no scan or label file of the user (--scan=PATH aside, the bundled scan) and writes no file";
  return std::nullopt;
}

std::optional<Invocation> smacDropIn(Case c, const Inputs& in, const std::string& out, std::string& why) {
  const std::string pcd = out + "/out.pcd";
  if (c == Case::UnknownOption) return Invocation{{"--no-such-option"}, "", {{"usage"}}};
  if (c == Case::WrongLengthLabels) {
    why = "reads no labels";
    return std::nullopt;
  }
  if (c == Case::TenMillionPoints) {
    why = "reads PCD files only (the 10-million-point scan is a .bin); see smac_segment for PCD input";
    return std::nullopt;
  }
  if (in.model().empty()) {
    why = "needs a model file (the shipped model), made with smac_train, which is not built";
    return std::nullopt;
  }
  const std::string env = in.dataDirPrefix();
  switch (c) {
    case Case::MissingFile: return Invocation{{in.file("no_such.pcd"), pcd}, env, {{"no_such.pcd"}}};
    case Case::EmptyFile: return Invocation{{in.file("empty.pcd"), pcd}, env, {{"empty.pcd"}}};
    case Case::TruncatedFile: return Invocation{{in.file("truncated.pcd"), pcd}, env, {{"truncated.pcd"}}};
    case Case::NanInfCoordinates:
      return Invocation{{in.file("naninf.pcd"), pcd}, env, {{"naninf.pcd"}}, true, {{"500 points"}}};
    case Case::UnwritableOutputDir: return std::nullopt;
    case Case::OutputEqualsInput:
      return Invocation{{in.file("good.pcd"), in.file("good.pcd")}, env, {{"good.pcd"}, {"overwrite"}}};
    case Case::FullDisk:
      return Invocation{{in.file("good.pcd"), pcd}, "ulimit -f 1; " + env, {{"out.pcd"}, {"disk full", "too large"}}};
    default: break;
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> smacScreenshot(Case c, const Inputs& in, const std::string& out, std::string& why) {
  const std::string png = out + "/out.png";
  switch (c) {
    case Case::MissingFile: return Invocation{{in.file("no_such.pcd"), png}, "", {{"no_such.pcd"}}};
    case Case::EmptyFile: return Invocation{{in.file("empty.pcd"), png}, "", {{"empty.pcd"}}};
    case Case::TruncatedFile: return Invocation{{in.file("truncated.pcd"), png}, "", {{"truncated.pcd"}}};
    case Case::UnknownOption: return Invocation{{"--no-such-option"}, "", {{"usage"}}};
    case Case::OutputEqualsInput:
      return Invocation{{in.file("good_color.pcd"), in.file("good_color.pcd")}, "", {{"good_color.pcd"}, {"overwrite"}}};
    case Case::WrongLengthLabels: why = "reads no label file"; return std::nullopt;
    case Case::TenMillionPoints:
      why = "renders a PCD that smac_segment wrote (the 10-million-point scan is a .bin)";
      return std::nullopt;
    default: break;
  }
  // The rest renders: an X server is needed (Xvfb, as scripts/pcl_viewer_check.sh does).
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
    why = "renders, and xvfb-run is not installed";
    return std::nullopt;
  }
  const std::string x = "xvfb-run -a ";
  switch (c) {
    case Case::NanInfCoordinates:
      return Invocation{{in.file("naninf_color.pcd"), png}, x, {{"naninf_color.pcd"}}, true, {{"wrote"}}};
    case Case::UnwritableOutputDir: return std::nullopt;
    case Case::FullDisk:
      // The limit inside the X session: Xvfb itself needs to write more than 1 KiB.
      return Invocation{{in.file("good_color.pcd"), png}, x + "sh -c 'ulimit -f 1; exec \"$0\" \"$@\"'",
                        {{"out.png"}, {"disk full", "too large"}}};
    default: break;
  }
  why = "unknown case";
  return std::nullopt;
}

std::optional<Invocation> benchmarkTool(Case c, const Inputs&, const std::string&, std::string& why) {
  if (c == Case::UnknownOption)
    return Invocation{{"--no-such-option"}, "", {{"no-such-option"}, {"unrecognized"}}};
  why = "reads no user file and writes none (its scans are bundled or synthetic)";
  return std::nullopt;
}

const std::vector<ToolSpec>& tools() {
  static const std::vector<ToolSpec> specs = {
      {"smac_project", "", smacProject},
      {"smac_simulate", "", smacSimulate},
      {"smac_sim_report", "", smacSimReport},
      {"bench_projection", "benchmarks", benchmarkTool},
      {"bench_simulator", "benchmarks", benchmarkTool},
      {"bench_evaluator", "benchmarks", benchmarkTool},
      {"bench_backends", "benchmarks", benchmarkTool},
      {"bench_network", "benchmarks", benchNetwork},
      {"smac_train", "", smacTrain},
      {"smac_score_model", "", smacScoreModel},
      {"smac_model_info", "", smacModelInfo},
      {"smac_average_models", "", smacAverageModels},
      {"smac_pseudo_label", "", smacPseudoLabel},
      {"smac_adapt_bn", "", smacAdaptBn},
      {"smac_adapt_prior", "", smacAdaptPrior},
      {"smac_infer", "", smacInfer},
      {"smac_segment", "", smacSegment},
      {"smac_drop_in", "../examples", smacDropIn},
      {"smac_screenshot", "../examples", smacScreenshot},
      {"smac_evaluate", "", smacEvaluate},
  };
  return specs;
}

// --- checks ----------------------------------------------------------------------------

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return s;
}

/// Size, modification time and (for files below 1 MB) content of each input.
struct Snapshot {
  std::map<std::string, std::string> state;
  static Snapshot of(const std::vector<std::string>& files) {
    Snapshot s;
    for (const auto& f : files) {
      struct stat st {};
      ::stat(f.c_str(), &st);
      std::string key = std::to_string(st.st_size) + "@" + std::to_string(st.st_mtim.tv_sec) + "." +
                        std::to_string(st.st_mtim.tv_nsec);
      if (st.st_size < (1 << 20)) {
        std::ifstream in(f, std::ios::binary);
        key += std::string(std::istreambuf_iterator<char>(in), {});
      }
      s.state[f] = key;
    }
    return s;
  }
};

std::vector<std::string> filesUnder(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (!it->is_directory()) out.push_back(it->path().string());
  return out;
}

class BadInputMatrix : public ::testing::TestWithParam<std::tuple<std::size_t, Case>> {};

TEST_P(BadInputMatrix, ClearMessageNonZeroExitInputsUntouchedNoPartialOutput) {
  const ToolSpec& tool = tools()[std::get<0>(GetParam())];
  const Case c = std::get<1>(GetParam());
  const std::string exe = std::string(PCL_SMAC_TOOLS_DIR) + "/" + (tool.subdir.empty() ? "" : tool.subdir + "/") +
                          tool.name;
  if (!fs::exists(exe)) GTEST_SKIP() << tool.name << " is not built in this tree (" << exe << ")";

  const Inputs& inputs = Inputs::get();
  ScratchDir scratch;
  const std::string out = scratch.file("out");
  fs::create_directories(out);
  std::string why;
  std::optional<Invocation> inv = tool.make(c, inputs, out, why);
  if (c == Case::UnwritableOutputDir && why.empty()) {
    // The same good run as FullDisk, with its output directed to an unwritable directory.
    std::optional<Invocation> good = tool.make(Case::FullDisk, inputs, out, why);
    if (good) {
      const std::string bad_dir = unwritableDirectory(scratch);
      inv = good;
      // Keep the rest of the prefix (environment, xvfb-run); drop the file-size limit.
      const std::string ulimit = "ulimit -f 1;";
      const auto at = inv->prefix.find(ulimit);
      if (at != std::string::npos) inv->prefix.erase(at, ulimit.size());
      inv->may_remain.clear();
      for (auto& a : inv->args)
        if (a.rfind(out, 0) == 0) a = bad_dir + a.substr(out.size());
      inv->message = {{bad_dir}};
    }
  }
  if (!inv) GTEST_SKIP() << tool.name << " / " << caseName(c) << ": not applicable: " << why;

  const std::vector<std::string> input_files = inputs.all();
  const Snapshot before = Snapshot::of(input_files);
  const auto r = pcl_smac_test::runTool(exe, inv->args, inv->prefix);
  const std::string msg = lower(r.output);

  EXPECT_LT(r.exit_code, 128) << "killed by a signal: " << r.output;
  EXPECT_EQ(msg.find("addresssanitizer"), std::string::npos) << r.output;
  EXPECT_EQ(msg.find("runtime error:"), std::string::npos) << r.output;
  EXPECT_EQ(msg.find("leaksanitizer"), std::string::npos) << r.output;
  if (inv->may_succeed && r.exit_code == 0) {
    if (inv->writes_output) {
      EXPECT_FALSE(filesUnder(out).empty()) << "succeeded without writing its output: " << r.output;
    }
  } else {
    EXPECT_NE(r.exit_code, 0) << r.output;
    for (const auto& f : filesUnder(out)) {
      const std::string name = fs::path(f).filename().string();
      const bool allowed = std::find(inv->may_remain.begin(), inv->may_remain.end(), name) != inv->may_remain.end();
      EXPECT_TRUE(allowed) << "left output behind: " << f;
    }
  }
  const bool handled = inv->may_succeed && r.exit_code == 0;
  if (handled) {
    EXPECT_EQ(msg.find(" nan "), std::string::npos) << "NaN in the output: " << r.output;
  }
  for (const auto& alternatives : handled ? inv->success_message : inv->message) {
    bool found = false;
    for (const auto& a : alternatives) found = found || msg.find(lower(a)) != std::string::npos;
    EXPECT_TRUE(found) << "message lacks '" << alternatives.front() << "': " << r.output;
  }
  // No temporary next to the inputs either.
  for (const auto& f : inputs.all()) EXPECT_EQ(f.find(".tmp-"), std::string::npos) << f;
  const Snapshot after = Snapshot::of(input_files);
  for (const auto& [file, state] : before.state) EXPECT_TRUE(after.state.at(file) == state) << file << " changed";
  // The tool's own message line (PCL / VTK / libpng may print theirs first).
  std::string line = r.output.substr(0, r.output.find('\n'));
  for (std::size_t pos = 0; pos < r.output.size();) {
    const std::size_t end = std::min(r.output.find('\n', pos), r.output.size());
    const std::string l = r.output.substr(pos, end - pos);
    if (l.rfind(tool.name + ":", 0) == 0 || l.find(": error:") != std::string::npos) {
      line = l;
      break;
    }
    pos = end + 1;
  }
  RecordProperty("outcome", "exit " + std::to_string(r.exit_code) + ": " + line);
  std::printf("[matrix] %s | %s | exit %d | %s\n", tool.name.c_str(), caseName(c).c_str(), r.exit_code, line.c_str());
}

std::string paramName(const ::testing::TestParamInfo<std::tuple<std::size_t, Case>>& info) {
  return tools()[std::get<0>(info.param)].name + "_" + caseName(std::get<1>(info.param));
}

std::vector<std::size_t> toolIndices() {
  std::vector<std::size_t> v(tools().size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

INSTANTIATE_TEST_SUITE_P(AllTools, BadInputMatrix,
                         ::testing::Combine(::testing::ValuesIn(toolIndices()), ::testing::ValuesIn(kAllCases)),
                         paramName);

// With the limit raised, the 10-million-point scan is handled, not refused.
TEST(BadInputMatrixLimits, SmacProjectHandlesTenMillionPointsWhenTheLimitIsRaised) {
  const std::string exe = std::string(PCL_SMAC_TOOLS_DIR) + "/smac_project";
  if (!fs::exists(exe)) GTEST_SKIP() << "smac_project is not built";
  ScratchDir scratch;
  const auto r = pcl_smac_test::runTool(
      exe, {Inputs::get().tenMillionPoints(), scratch.file("big.png"), "--max-points", "20000000"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("10000000 points"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(scratch.file("big.png")));
}

}  // namespace
