// smac_simulate: writes simulated LiDAR scans in the SemanticKITTI layout,
// <out>/sequences/NN/velodyne/NNNNNN.bin and labels/NNNNNN.label (optionally pcd/NNNNNN.pcd),
// deterministic for a seed. Every file is written under a temporary name and renamed; a
// scan counts as done once its .bin exists (written last), so an interrupted run resumes
// where it stopped. A manifest records the settings; resuming with other settings is refused.
#include <atomic>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/ego_speed_option.h"
#include "common/scene_option.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/memory_reuse.h"
#include "pcl_smac/sim/random.h"
#include "pcl_smac/sim/simulator.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace pcl_smac;

namespace {

struct Job {
  int sequence;
  int index;
};

std::string scanName(int index) {
  char b[16];
  std::snprintf(b, sizeof b, "%06d", index);
  return b;
}

// Seeds: independent scans get one seed each; a drive gets one seed per sequence.
std::uint64_t sequenceSeed(std::uint64_t seed, int sequence) { return sim::mix64(seed * 1000003ull + static_cast<std::uint64_t>(sequence)); }
std::uint64_t scanSeed(std::uint64_t seed, int sequence, int index) {
  return sim::mix64(sequenceSeed(seed, sequence) + static_cast<std::uint64_t>(index) * 0x9E3779B97F4A7C15ull);
}

void writePoses(const std::string& path, const std::vector<Eigen::Matrix4f>& poses) {
  std::ostringstream o;
  o.precision(9);
  for (const auto& m : poses) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) o << m(r, c) << (r == 2 && c == 3 ? "\n" : " ");
  }
  const std::string text = o.str();
  writeFileAtomic(path, text.data(), text.size());
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_simulate", [&]() {
    // Every scan allocates and frees megabytes (rays, meshes, BVH, cloud): keep them for the
    // next scan instead of faulting fresh pages in (docs/simulator.md, "Speed").
    keepFreedMemoryForReuse();
    std::string out, sequences_text, sensor_name, scene_path, mode;
    double ego_speed_max = 0.0;
    int scans = 0, threads = 0;
    std::uint64_t seed = 7;
    bool pcd = false;
    po::options_description opts("Usage: smac_simulate --out DIR --sequences 00,01 --scans N [options]");
    opts.add_options()("help,h", "show this help")
        ("out", po::value(&out), "dataset root to write (sequences/NN/velodyne, labels)")
        ("sequences", po::value(&sequences_text)->default_value("00"), "sequences to write, e.g. 00,01 or 0-7")
        ("scans", po::value(&scans), "scans per sequence")
        ("seed", po::value(&seed)->default_value(7), "random seed (same seed, same bytes)")
        ("sensor", po::value(&sensor_name)->default_value("hdl64"), "sensor preset (hdl64, hdl32, vlp16, os1-128) or YAML file")
        ("mode", po::value(&mode)->default_value("independent"),
         "independent: a new scene per scan; drive: the ego drives through one scene per sequence")
        ("rolling-shutter", po::bool_switch(), "fire columns over the sweep while everything moves")
        ("deskew", po::bool_switch(), "rolling shutter, then every point in the frame at mid-sweep, facing forward (SemanticKITTI)")
        ("pcd", po::bool_switch(&pcd), "also write pcd/NNNNNN.pcd (PointXYZI, binary compressed)")
        ("threads", po::value(&threads)->default_value(0), "worker threads (0: all cores)");
    tools::addSceneOption(opts, scene_path);
    tools::addEgoSpeedOption(opts, ego_speed_max);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts);
    if (!vm) return 0;  // --help
    if (out.empty()) throw tools::UsageError{"--out DIR is required"};
    if (!vm->count("scans")) throw tools::UsageError{"--scans N is required"};
    if (scans < 1) throw tools::UsageError{"--scans must be at least 1 (got " + std::to_string(scans) + ")"};
    if (mode != "independent" && mode != "drive")
      throw tools::UsageError{"--mode must be independent or drive (got '" + mode + "')"};
    const std::vector<int> sequences = parseSequenceList(sequences_text);
    if (sequences.empty()) throw tools::UsageError{"--sequences lists no sequence"};

    sim::SimulatorParams params;
    params.sensor = SensorParams::fromNameOrFile(sensor_name);
    params.scene = tools::sceneFromOption(scene_path);
    params.rolling_shutter = (*vm)["rolling-shutter"].as<bool>();
    params.deskew = (*vm)["deskew"].as<bool>();
    tools::applyEgoSpeedOption(params, ego_speed_max);
    const sim::Simulator simulator(params);
    const bool drive = mode == "drive";

    // The output must be creatable and writable before any work starts.
    std::error_code ec;
    fs::create_directories(fs::path(out) / "sequences", ec);
    if (ec) throw fileError(out, "cannot create the output directory: " + ec.message());
    std::ostringstream manifest;
    manifest << "generator: smac_simulate\nseed: " << seed << "\nsensor: " << params.sensor.name << "\nmode: " << mode
             << "\nrolling_shutter: " << (params.rolling_shutter ? "true" : "false")
             << "\ndeskew: " << (params.deskew ? "true" : "false") << "\n";
    manifest << "ego_speed_max: " << params.ego_speed_max << "\n";
    if (!scene_path.empty()) manifest << "scene: " << scene_path << "\n";
    // A drive's scene depends on its length; independent scans do not (more can be added later).
    if (drive) manifest << "scans: " << scans << "\n";
    const std::string manifest_path = (fs::path(out) / "simulation.yaml").string();
    if (fs::exists(manifest_path)) {
      std::ifstream in(manifest_path);
      std::stringstream old;
      old << in.rdbuf();
      if (old.str() != manifest.str())
        throw fileError(manifest_path, "the output holds scans made with other settings; use another --out or the same "
                                       "--seed/--sensor/--scene/--mode (and --scans for a drive) to resume");
    } else {
      writeFileAtomic(manifest_path, manifest.str().data(), manifest.str().size());
    }

    std::vector<Job> jobs;
    std::size_t skipped = 0;
    for (int seq : sequences) {
      for (const char* kind : {"velodyne", "labels", "pcd"}) {
        if (std::string(kind) == "pcd" && !pcd) continue;
        fs::create_directories(fs::path(out) / "sequences" / sequenceName(seq) / kind, ec);
        if (ec) throw fileError(out, "cannot create sequence directory: " + ec.message());
      }
      // Temporaries of a killed run (the rename never happened) are removed.
      for (const char* kind : {"velodyne", "labels", "pcd"}) {
        const fs::path folder = fs::path(out) / "sequences" / sequenceName(seq) / kind;
        if (!fs::is_directory(folder)) continue;
        for (const auto& e : fs::directory_iterator(folder))
          if (e.path().filename().string().find(".tmp-") != std::string::npos) fs::remove(e.path(), ec);
      }
      for (int i = 0; i < scans; ++i) {
        const std::string name = scanName(i);
        const bool done = fs::exists(sequenceFilePath(out, seq, "velodyne", name, ".bin")) &&
                          fs::exists(sequenceFilePath(out, seq, "labels", name, ".label")) &&
                          (!pcd || fs::exists(sequenceFilePath(out, seq, "pcd", name, ".pcd")));
        if (done)
          ++skipped;
        else
          jobs.push_back({seq, i});
      }
      if (drive) writePoses(sequenceFilePath(out, seq, ".", "poses", ".txt"), simulator.sequencePoses(sequenceSeed(seed, seq), scans));
    }
    if (skipped) std::fprintf(stderr, "smac_simulate: %zu scans already complete, resuming with %zu\n", skipped, jobs.size());

    tools::ProgressBar bar("simulating", jobs.size(), "scans");
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex error_mutex;
    const int n_threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (int t = 0; t < n_threads; ++t)
      pool.emplace_back([&]() {
        for (std::size_t j = next++; j < jobs.size() && !failed; j = next++) {
          try {
            const Job& job = jobs[j];
            const sim::SimulatedScan scan = drive ? simulator.sequenceScan(sequenceSeed(seed, job.sequence), scans, job.index)
                                                  : simulator.scan(scanSeed(seed, job.sequence, job.index));
            const std::string name = scanName(job.index);
            writeLabels(sequenceFilePath(out, job.sequence, "labels", name, ".label"), scan.labels);
            if (pcd) writePcd(sequenceFilePath(out, job.sequence, "pcd", name, ".pcd"), scan.cloud);
            writeBin(sequenceFilePath(out, job.sequence, "velodyne", name, ".bin"), scan.cloud);  // last: marks done
            bar.advance();
          } catch (...) {
            std::lock_guard<std::mutex> lock(error_mutex);
            if (!error) error = std::current_exception();
            failed = true;
          }
        }
      });
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    bar.finish();
    std::printf("smac_simulate: wrote %zu scans (%zu already present) to %s at %.1f scans/s\n", jobs.size(), skipped,
                out.c_str(), bar.rate());
    return 0;
  });
}
