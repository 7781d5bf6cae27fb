#include "pcl_smac/core/stage_observer.h"

namespace pcl_smac {
namespace {
thread_local const StageObserver* current = nullptr;
}  // namespace

void stageDone(const char* stage) {
  if (current && *current) (*current)(stage);
}

ScopedStageObserver::ScopedStageObserver(const StageObserver* observer) : previous_(current) {
  current = observer && *observer ? observer : nullptr;
}

ScopedStageObserver::~ScopedStageObserver() { current = previous_; }

}  // namespace pcl_smac
