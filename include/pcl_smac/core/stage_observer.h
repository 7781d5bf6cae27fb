#pragma once
/// \file stage_observer.h
/// A hook on the stages of the panoptic pipeline as they end, for benchmarks and profilers:
/// they time the pipeline's own code rather than a copy of it. The observer is called on the
/// thread that runs segment(), once at the end of each stage, with the stage's name:
///   "projection", "network", "foreground", then inside the SMAC instance back-end
///   "bev_grid", "sma_mlp", "sma", "bfs" (once per class group with per-class clustering),
///   "instances" (the end of clustering, every back-end), "back_projection", "voting".
/// A stage's time is the time since the previous call (or since segment() began).

#include <functional>

namespace pcl_smac {

using StageObserver = std::function<void(const char* stage)>;

/// Tells this thread's observer, if one is set, that `stage` has ended.
void stageDone(const char* stage);

/// Makes `observer` this thread's stage observer while the object lives (an empty one
/// leaves none); the previous observer comes back afterwards.
class ScopedStageObserver {
 public:
  explicit ScopedStageObserver(const StageObserver* observer);
  ~ScopedStageObserver();
  ScopedStageObserver(const ScopedStageObserver&) = delete;
  ScopedStageObserver& operator=(const ScopedStageObserver&) = delete;

 private:
  const StageObserver* previous_;
};

}  // namespace pcl_smac
