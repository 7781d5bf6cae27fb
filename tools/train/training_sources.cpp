#include "train/training_sources.h"

#include <algorithm>
#include <memory>
#include <numeric>
#include <random>

#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/sim/random.h"

namespace pcl_smac::tools {

net::LabeledScan readLabelledScan(const ScanFile& file) {
  net::LabeledScan s;
  readCloud(file.scan, s.cloud);
  s.labels = readLabels(file.labels, static_cast<long long>(s.cloud.size()));
  return s;
}

std::vector<ScanFile> splitFrames(const std::string& root, const std::vector<int>& sequences) {
  const SemanticKittiDataset ds(root);
  std::vector<ScanFile> frames;
  const auto present = ds.sequences();
  for (const int s : sequences) {
    if (std::find(present.begin(), present.end(), s) == present.end()) continue;
    for (const auto& name : ds.scanNames(s))
      if (ds.hasLabels(s, name)) frames.push_back({ds.scanPath(s, name), ds.labelPath(s, name), sequenceName(s) + "/" + name});
  }
  return frames;
}

std::vector<ScanFile> labelledFrames(const std::vector<std::string>& roots) {
  std::vector<ScanFile> frames;
  for (const auto& root : roots) {
    std::size_t found = 0;
    for (const ScanFile& f : listScanFiles(root))
      if (!f.labels.empty()) {
        frames.push_back(f);
        ++found;
      }
    if (found == 0) throw fileError(root, "holds no labelled scans (labels/*.label beside velodyne/*.bin)");
  }
  return frames;
}

net::ScanSource framesSource(std::vector<ScanFile> frames, std::uint64_t seed) {
  if (frames.empty()) throw Error("no labelled frames to train on");
  return [frames = std::move(frames), seed](std::uint64_t index) {
    const std::uint64_t n = frames.size(), epoch = index / n;
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::mt19937_64 rng(seed * 7919 + epoch);
    std::shuffle(perm.begin(), perm.end(), rng);
    return readLabelledScan(frames[perm[index % n]]);
  };
}

net::ScanSource simulatorSource(const sim::SimulatorParams& params, const sim::DomainRandomization& dr) {
  const auto fixed = std::make_shared<sim::Simulator>(params);
  return [fixed, dr](std::uint64_t index) {
    const std::uint64_t seed = index + 1;
    const sim::Simulator simulator(sim::randomizedParams(fixed->params(), dr, seed));
    sim::SimulatedScan s = simulator.scan(seed);
    sim::randomizeRemission(s.cloud, dr, seed, fixed->params().sensor.intensity_scale);
    return net::LabeledScan{std::move(s.cloud), std::move(s.labels)};
  };
}

net::ScanSource mixedSource(net::ScanSource real, net::ScanSource simulated, double sim_share, std::uint64_t seed) {
  if (!(sim_share >= 0.0 && sim_share <= 1.0)) throw Error("the simulated share must be within [0, 1]");
  return [real = std::move(real), simulated = std::move(simulated), sim_share, seed](std::uint64_t index) {
    const double u = static_cast<double>(sim::mix64(sim::mix64(seed) ^ index) >> 11) * (1.0 / 9007199254740992.0);
    return u < sim_share ? simulated(index) : real(index);
  };
}

}  // namespace pcl_smac::tools
