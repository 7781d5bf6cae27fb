// soak_facade: pushes many scans through one pcl::SMACPanopticSegmentation and records the
// resident memory and the open file descriptors every --every scans, then prints their growth
// between the first record and the last. The scans cycle through a pool: real scans from
// ../shared/data when present, the bundled simulated scan, freshly simulated scans (when the
// simulator is built), and variants of them (every 2nd / 7th / 50th point, 20 % NaN points, all
// NaN, a single point, empty). --semantics rule replaces the network by a user SemanticBackend
// set through setSemanticBackend() (a geometric rule, cheap), so that long soaks exercise the
// facade, the projection, the clustering and the voting without the network's cost.
// Exit 1 when a scan fails or the growth exceeds --max-rss-growth-percent / the descriptor count
// changes.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/smac_panoptic_segmentation.h"
#ifdef PCL_SMAC_SOAK_HAVE_SIM
#include "pcl_smac/sim/simulator.h"
#endif

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {

/// Resident set size of this process, kB (VmRSS of /proc/self/status).
long residentKb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long kb = -1;
  while (in >> key) {
    if (key == "VmRSS:") {
      in >> kb;
      break;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return kb;
}

/// Open file descriptors of this process (entries of /proc/self/fd, less the one listing it).
long openDescriptors() {
  long n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
  return n - 1;
}

/// A user backend: semantics from the geometry (ground, cars near the sensor, buildings), offsets
/// towards the centre of a 4 m grid cell for cars, so that the clustering has instances to find.
class RuleBackend : public SemanticBackend {
 public:
  RuleBackend(const ClassConfig& classes, SensorParams sensor) : sensor_(std::move(sensor)), classes_(classes.numClasses()) {
    for (int t = 0; t < classes.numClasses(); ++t) {
      const std::string n = classes.trainName(t);
      if (n == "road") road_ = t;
      if (n == "car") car_ = t;
      if (n == "building") building_ = t;
    }
  }
  std::string name() const override { return "rule"; }
  SensorParams sensor() const override { return sensor_; }
  PixelPrediction predict(const RangeImage& image) override {
    PixelPrediction p;
    p.height = image.height;
    p.width = image.width;
    p.num_classes = classes_;
    p.semantic.assign(image.pixelCount(), 0);
    p.offset_xy.assign(image.pixelCount() * 2, 0.0f);
    for (std::size_t i = 0; i < image.pixelCount(); ++i) {
      if (image.pixel_point[i] < 0) continue;
      const float x = image.xyz[3 * i], y = image.xyz[3 * i + 1], z = image.xyz[3 * i + 2];
      if (z < -1.3f) {
        p.semantic[i] = road_;
      } else if (image.range[i] < 25.0f && z < 0.5f) {
        p.semantic[i] = car_;
        p.offset_xy[2 * i] = 4.0f * std::round(x / 4.0f) - x;
        p.offset_xy[2 * i + 1] = 4.0f * std::round(y / 4.0f) - y;
      } else {
        p.semantic[i] = building_;
      }
    }
    return p;
  }

 private:
  SensorParams sensor_;
  int classes_ = 0, road_ = 0, car_ = 0, building_ = 0;
};

struct PoolScan {
  std::string name;
  Cloud::Ptr cloud;
};

Cloud::Ptr everyNth(const Cloud& in, std::size_t n) {
  Cloud::Ptr out(new Cloud);
  for (std::size_t i = 0; i < in.size(); i += n) out->push_back(in[i]);
  return out;
}

Cloud::Ptr withNaN(const Cloud& in, std::size_t every) {
  Cloud::Ptr out(new Cloud(in));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < out->size(); i += every) (*out)[i].x = (*out)[i].y = (*out)[i].z = nan;
  out->is_dense = false;
  return out;
}

/// The scans a soak cycles through: real ones first (when present), then simulated, then variants.
std::vector<PoolScan> makePool(int simulated, unsigned seed) {
  std::vector<PoolScan> base;
  const auto add = [&](const std::string& name, const std::string& path) {
    Cloud::Ptr c(new Cloud);
    readCloud(path, *c);
    base.push_back({name, c});
  };
  const std::filesystem::path shared(PCL_SMAC_SHARED_DATA);
  for (const char* rel : {"semantickitti/sequences/00/velodyne/000000.bin", "semantickitti/sequences/00/velodyne/000001.bin",
                          "kitti_unlabeled/000003.bin", "ouster128/000000.pcd"})
    if (std::filesystem::exists(shared / rel)) add(std::string("real ") + rel, (shared / rel).string());
  add("bundled sim_hdl64.bin", dataFile("samples/sim_hdl64.bin"));
#ifdef PCL_SMAC_SOAK_HAVE_SIM
  const sim::Simulator simulator;
  for (int i = 0; i < simulated; ++i)
    base.push_back({"simulated seed " + std::to_string(seed + i), Cloud::Ptr(new Cloud(simulator.scan(seed + i).cloud))});
#else
  (void)simulated;
  (void)seed;
#endif
  std::vector<PoolScan> pool = base;
  for (const PoolScan& s : base) {
    pool.push_back({s.name + ", every 2nd point", everyNth(*s.cloud, 2)});
    pool.push_back({s.name + ", every 7th point", everyNth(*s.cloud, 7)});
    pool.push_back({s.name + ", every 50th point", everyNth(*s.cloud, 50)});
    pool.push_back({s.name + ", 20 % NaN", withNaN(*s.cloud, 5)});
  }
  pool.push_back({"all NaN", withNaN(*everyNth(*base[0].cloud, 10), 1)});
  pool.push_back({"one point", everyNth(*base[0].cloud, base[0].cloud->size())});
  pool.push_back({"empty", Cloud::Ptr(new Cloud)});
  return pool;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("soak_facade", [&]() {
    int scans = 10000, every = 500, simulated = 3;
    unsigned seed = 1, threads = 1;
    double max_growth = 2.0;
    std::string semantics, model;
    po::options_description opts("Usage: soak_facade [options]");
    opts.add_options()("help,h", "show this help")
        ("scans", po::value(&scans)->default_value(10000), "scans to segment")
        ("every", po::value(&every)->default_value(500), "record RSS and descriptors every this many scans")
        ("semantics", po::value(&semantics)->default_value("network"),
         "network (the shipped model or --model) or rule (a cheap user SemanticBackend)")
        ("model", po::value(&model), "model file (default: the shipped model)")
        ("simulated", po::value(&simulated)->default_value(3), "simulated scans in the pool (needs the simulator)")
        ("seed", po::value(&seed)->default_value(1), "seed of the first simulated scan")
        ("threads", po::value(&threads)->default_value(1), "threads for the network (0 = all cores)")
        ("max-rss-growth-percent", po::value(&max_growth)->default_value(2.0),
         "exit 1 when RSS at the last record exceeds the first record by more than this");
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts);
    if (!vm) return 0;
    if (scans < 1 || every < 1) throw tools::UsageError{"--scans and --every must be positive"};
    if (semantics != "network" && semantics != "rule") throw tools::UsageError{"--semantics is network or rule"};

    const std::vector<PoolScan> pool = makePool(simulated, seed);
    std::printf("soak_facade: %d scans, semantics %s, a pool of %zu scans:\n", scans, semantics.c_str(), pool.size());
    for (const PoolScan& s : pool) std::printf("  %8zu points  %s\n", s.cloud->size(), s.name.c_str());

    pcl::SMACPanopticSegmentation<pcl::PointXYZI> seg;
    seg.setNumberOfThreads(threads);
    if (!model.empty()) seg.setModelFile(model);
    if (semantics == "rule") seg.setSemanticBackend(std::make_shared<RuleBackend>(ClassConfig::loadDefault(), SensorParams::hdl64()));

    pcl::PointCloud<pcl::PointXYZL> out;
    std::vector<pcl::PointIndices> instances;
    long first_rss = -1, first_fds = -1, last_rss = -1, last_fds = -1;
    std::size_t points = 0, instance_total = 0;
    const auto t0 = std::chrono::steady_clock::now();
    std::printf("%8s %10s %6s %10s %12s\n", "scans", "RSS MB", "fds", "seconds", "instances");
    for (int i = 1; i <= scans; ++i) {
      const PoolScan& s = pool[static_cast<std::size_t>(i - 1) % pool.size()];
      seg.setInputCloud(s.cloud);
      seg.segment(out, instances);
      if (out.size() != s.cloud->size())
        throw Error("scan " + std::to_string(i) + " (" + s.name + "): " + std::to_string(out.size()) +
                    " labels for " + std::to_string(s.cloud->size()) + " points");
      points += s.cloud->size();
      instance_total += instances.size();
      if (i % every == 0 || i == scans) {
        last_rss = residentKb();
        last_fds = openDescriptors();
        if (first_rss < 0) first_rss = last_rss, first_fds = last_fds;
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("%8d %10.1f %6ld %10.1f %12zu\n", i, last_rss / 1024.0, last_fds, secs, instance_total);
        std::fflush(stdout);
      }
    }
    const double growth = 100.0 * static_cast<double>(last_rss - first_rss) / static_cast<double>(first_rss);
    std::printf("growth from the first record to scan %d: RSS %+ld kB (%+.2f %%), descriptors %ld -> %ld; %zu points\n",
                scans, last_rss - first_rss, growth, first_fds, last_fds, points);
    if (growth > max_growth || last_fds != first_fds) {
      std::printf("soak_facade: FAILED (RSS growth above %.2f %% or descriptors changed)\n", max_growth);
      return 1;
    }
    return 0;
  });
}
