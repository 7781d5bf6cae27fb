#include "pcl_smac/net/class_prior_adaptation.h"

#include <string>

#include "pcl_smac/core/error.h"
#include "pcl_smac/net/image_tensors.h"

namespace pcl_smac::net {

ClassLogits occupiedPixelLogits(SmacNet& net, const std::vector<RangeImage>& images, const ModelInfo& info) {
  using RemissionInput = ModelInfo::RemissionInput;
  const bool per_pixel = info.remission_input != RemissionInput::kScanMean;
  const bool flattened = info.remission_input != RemissionInput::kPerPixel;
  std::vector<torch::Tensor> rows;
  std::size_t total = 0;
  net->eval();
  torch::NoGradGuard no_grad;
  for (const RangeImage& image : images) {
    auto [input, geometry] = imageTensors(image);
    geometry = torch::nan_to_num(geometry, 0.0, 0.0, 0.0);
    torch::Tensor logits;
    if (per_pixel) logits = net->forward(torch::nan_to_num(input, 0.0, 0.0, 0.0), geometry).logits;
    if (flattened) {
      flattenRemission(input, image, info.normalization);
      const torch::Tensor second = net->forward(torch::nan_to_num(input, 0.0, 0.0, 0.0), geometry).logits;
      logits = per_pixel ? ((torch::softmax(logits, 1) + torch::softmax(second, 1)) * 0.5).log() : second;
    }
    // 1 x C x H x W -> (H*W) x C, then the occupied pixels only.
    const torch::Tensor flat = logits.squeeze(0).permute({1, 2, 0}).reshape({-1, logits.size(1)}).to(torch::kFloat);
    std::vector<int64_t> occupied;
    for (std::size_t i = 0; i < image.pixelCount(); ++i)
      if (image.pixel_point[i] >= 0) occupied.push_back(static_cast<int64_t>(i));
    rows.push_back(flat.index_select(0, torch::tensor(occupied, torch::kLong)).contiguous());
    total += occupied.size();
  }
  if (rows.empty()) return ClassLogits();
  const torch::Tensor all = torch::cat(rows, 0).contiguous();
  ClassLogits out(static_cast<Eigen::Index>(total), all.size(1));
  std::copy(all.data_ptr<float>(), all.data_ptr<float>() + all.numel(), out.data());
  return out;
}

std::vector<int> occupiedPixelTrainIds(const RangeImage& image, const std::vector<std::uint32_t>& labels,
                                       const ClassConfig& classes) {
  std::vector<int> out;
  for (std::size_t i = 0; i < image.pixelCount(); ++i) {
    const std::int32_t point = image.pixel_point[i];
    if (point < 0) continue;
    if (static_cast<std::size_t>(point) >= labels.size())
      throw Error("pixel labels: point " + std::to_string(point) + " has no label (" + std::to_string(labels.size()) +
                  " labels)");
    const int id = classes.toTrain(labels[point] & 0xFFFFu);
    out.push_back(id >= 0 && !classes.isIgnored(id) ? id : -1);
  }
  return out;
}

void addClassLogitOffsets(SmacNet& net, const std::vector<float>& offsets) {
  for (auto& item : net->named_parameters()) {
    if (item.key() != "sem_head.bias") continue;
    torch::Tensor& parameter = item.value();
    if (parameter.numel() != static_cast<int64_t>(offsets.size()))
      throw Error("class logit offsets: " + std::to_string(offsets.size()) + " offsets for a head of " +
                  std::to_string(parameter.numel()) + " classes");
    torch::NoGradGuard no_grad;
    parameter.add_(torch::tensor(offsets, parameter.options()));
    return;
  }
  throw Error("class logit offsets: the network has no semantic head bias");
}

}  // namespace pcl_smac::net
