#include "pcl_smac/core/pipeline/semantic_backend.h"

#include <atomic>

#include "pcl_smac/core/error.h"

namespace pcl_smac {
namespace {
std::atomic<SemanticBackendLoader> g_loader{nullptr};
}

void registerSemanticBackendLoader(SemanticBackendLoader loader) { g_loader.store(loader); }

std::unique_ptr<SemanticBackend> loadSemanticBackend(const std::string& model_path) {
  const SemanticBackendLoader loader = g_loader.load();
  if (!loader)
    throw fileError(model_path, "no network backend is linked (link pcl_smac::net, which registers the model loader)");
  return loader(model_path);
}

}  // namespace pcl_smac
