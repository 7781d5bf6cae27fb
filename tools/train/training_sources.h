#pragma once
// Where smac_train's scans come from: the train split of a SemanticKITTI root, every
// labelled frame of some roots (fine-tuning), the simulator with domain randomisation, or
// a mix of real frames and simulated scans.

#include <cstdint>
#include <string>
#include <vector>

#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/net/trainer.h"
#include "pcl_smac/sim/domain_randomization.h"
#include "pcl_smac/sim/simulator.h"

namespace pcl_smac::tools {

/// Reads a scan and its labels (`file.labels` must be set).
net::LabeledScan readLabelledScan(const ScanFile& file);

/// Labelled frames of a SemanticKITTI root's sequences (those present).
std::vector<ScanFile> splitFrames(const std::string& root, const std::vector<int>& sequences);

/// Every labelled frame under each root (any layout listScanFiles reads); throws
/// pcl_smac::Error naming a root that has none.
std::vector<ScanFile> labelledFrames(const std::vector<std::string>& roots);

/// Scan `index` is frames[perm_e[index % n]], with a fresh permutation perm_e for every
/// pass e = index / n through the frames (deterministic in `seed`).
net::ScanSource framesSource(std::vector<ScanFile> frames, std::uint64_t seed);

/// Scan `index` is the simulator's scan index + 1, its sensor and remission perturbed by
/// `dr` for that scan.
net::ScanSource simulatorSource(const sim::SimulatorParams& params, const sim::DomainRandomization& dr);

/// Scan `index` comes from `simulated` with probability `sim_share` (a hash of the index
/// and `seed`), else from `real`, each called with the same index.
net::ScanSource mixedSource(net::ScanSource real, net::ScanSource simulated, double sim_share, std::uint64_t seed);

}  // namespace pcl_smac::tools
