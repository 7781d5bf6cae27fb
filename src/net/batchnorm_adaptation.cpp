#include "pcl_smac/net/batchnorm_adaptation.h"

#include "pcl_smac/core/error.h"
#include "pcl_smac/net/image_tensors.h"

namespace pcl_smac::net {

void adaptBatchNorm(SmacNet& net, const std::vector<RangeImage>& images, const ModelInfo& info) {
  if (images.empty()) throw Error("BatchNorm adaptation needs at least one scan");
  std::vector<std::pair<torch::nn::BatchNorm2dImpl*, c10::optional<double>>> layers;
  for (const auto& m : net->modules(/*include_self=*/false))
    if (auto* bn = dynamic_cast<torch::nn::BatchNorm2dImpl*>(m.get())) {
      layers.push_back({bn, bn->options.momentum()});
      bn->reset_running_stats();
      bn->options.momentum(c10::nullopt);  // cumulative moving average over the passes
    }
  net->train();
  {
    torch::NoGradGuard no_grad;
    using RemissionInput = ModelInfo::RemissionInput;
    const bool per_pixel = info.remission_input != RemissionInput::kScanMean;
    const bool flattened = info.remission_input != RemissionInput::kPerPixel;
    for (const RangeImage& image : images) {
      auto [input, geometry] = imageTensors(image);
      geometry = torch::nan_to_num(geometry, 0.0, 0.0, 0.0);
      if (per_pixel) net->forward(torch::nan_to_num(input, 0.0, 0.0, 0.0), geometry);
      if (flattened) {
        flattenRemission(input, image, info.normalization);
        net->forward(torch::nan_to_num(input, 0.0, 0.0, 0.0), geometry);
      }
    }
  }
  for (auto& [bn, momentum] : layers) bn->options.momentum(momentum);
  net->eval();
}

}  // namespace pcl_smac::net
