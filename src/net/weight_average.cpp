#include "pcl_smac/net/weight_average.h"

#include <sstream>

#include "pcl_smac/core/error.h"
#include "sensor_header_fields.h"

namespace pcl_smac::net {
namespace {

// What must agree for the weights of two models to mean the same thing, as header text.
std::string compatibilityText(const ModelInfo& info) {
  std::ostringstream o;
  o << info.config.describe() << "\n" << toString(info.remission_input) << "\n";
  for (int i = 0; i < 5; ++i) o << info.normalization.mean[i] << " " << info.normalization.std[i] << "\n";
  detail::writeSensorFields(o, info.sensor);
  return o.str();
}

}  // namespace

LoadedModel averageModels(const std::vector<std::string>& paths, int expected_classes) {
  if (paths.empty()) throw Error("averageModels: no model to average");
  LoadedModel sum = readModel(paths.front(), expected_classes);
  const std::string reference = compatibilityText(sum.info);
  torch::NoGradGuard no_grad;
  auto parameters = sum.net->named_parameters();
  auto buffers = sum.net->named_buffers();
  for (std::size_t k = 1; k < paths.size(); ++k) {
    LoadedModel other = readModel(paths[k], expected_classes);
    if (other.info.config.describe() != sum.info.config.describe())
      throw fileError(paths[k], "architecture " + other.info.config.describe() + " differs from " + paths.front() +
                                    "'s (" + sum.info.config.describe() + "): weights cannot be averaged");
    if (compatibilityText(other.info) != reference)
      throw fileError(paths[k], "sensor, input normalisation or remission input differs from " + paths.front() +
                                    "'s: weights cannot be averaged");
    for (const auto& p : other.net->named_parameters()) parameters[p.key()].add_(p.value());
    for (const auto& b : other.net->named_buffers())
      if (b.value().is_floating_point()) buffers[b.key()].add_(b.value());
  }
  const double n = static_cast<double>(paths.size());
  for (auto& p : parameters) p.value().div_(n);
  for (auto& b : buffers)
    if (b.value().is_floating_point()) b.value().div_(n);
  std::string from;
  for (const std::string& p : paths) from += (from.empty() ? "" : ", ") + p;
  sum.info.notes["averaged_from"] = from;
  return sum;
}

}  // namespace pcl_smac::net
