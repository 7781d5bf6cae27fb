#include "network_flops.h"

#include <map>

#include <torch/csrc/autograd/profiler_legacy.h>

#include "pcl_smac/net/blocks.h"

namespace bench_flops {
namespace prof = torch::autograd::profiler;

double clsaAttendFlops(int neighbours, int hidden, int channels, double pixels) {
  const double mlp = 2.0 * (5.0 * hidden + 1.0 * hidden * hidden + 1.0 * hidden * channels) + 2.0 * hidden + channels;
  return pixels * (neighbours * (mlp + 6.0 * channels) + channels);
}

namespace {

// FLOPs of the fused CLSA attention of every ClsaConv below `block` at `pixels` pixels.
double clsaFlopsOf(const torch::nn::Module& block, double pixels) {
  double flops = 0;
  for (const auto& module : block.modules(/*include_self=*/true)) {
    const auto* clsa = module->as<pcl_smac::net::ClsaConvImpl>();
    if (!clsa) continue;
    std::map<std::string, torch::Tensor> p;
    for (const auto& item : clsa->named_parameters()) p[item.key()] = item.value();
    // The weight MLP as ClsaConv builds it: 1x1 convolutions 5 -> hidden -> hidden -> channels.
    if (!p.count("mlp.0.weight") || !p.count("mlp.4.weight")) continue;
    const int hidden = static_cast<int>(p["mlp.0.weight"].size(0));
    const int channels = static_cast<int>(p["mlp.4.weight"].size(0));
    flops += clsaAttendFlops(static_cast<int>(clsa->offsets().size()), hidden, channels, pixels);
  }
  return flops;
}

double profiledFlops(const prof::thread_event_lists& lists) {
  double flops = 0;
  for (const auto& list : lists)
    for (const auto& e : list) flops += static_cast<double>(const_cast<prof::LegacyEvent&>(e).flops());
  return flops;
}

}  // namespace

std::vector<BlockFlops> countForwardFlops(pcl_smac::net::SmacNet& net, const torch::Tensor& input,
                                          const torch::Tensor& geometry) {
  torch::NoGradGuard no_grad;
  std::map<std::string, std::shared_ptr<torch::nn::Module>> children;
  for (const auto& item : net->named_children()) children[item.key()] = item.value();
  const prof::ProfilerConfig config(prof::ProfilerState::CPU, /*report_input_shapes=*/true, /*profile_memory=*/false,
                                    /*with_stack=*/false, /*with_flops=*/true);
  std::vector<BlockFlops> out;
  const pcl_smac::net::BlockObserver observer = [&](const std::string& name, const torch::Tensor& in,
                                                    const torch::Tensor&, double) {
    BlockFlops b;
    b.block = name;
    b.profiled = profiledFlops(prof::disableProfilerLegacy());
    const auto it = children.find(name);
    if (it != children.end()) b.clsa = clsaFlopsOf(*it->second, static_cast<double>(in.size(0) * in.size(2) * in.size(3)));
    out.push_back(b);
    prof::enableProfilerLegacy(config);  // the next block
  };
  prof::enableProfilerLegacy(config);
  net->forward(input, geometry, observer);
  prof::disableProfilerLegacy();
  return out;
}

}  // namespace bench_flops
