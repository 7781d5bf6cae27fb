// The Trainer's part in data-parallel training (the group's collectives are in distributed.cpp).
#include "pcl_smac/core/error.h"
#include "pcl_smac/net/distributed.h"
#include "pcl_smac/net/trainer.h"

namespace pcl_smac::net {

void Trainer::setProcessGroup(std::shared_ptr<ProcessGroup> group) {
  group_ = std::move(group);
  if (!writes()) opt_.ema_decay = 0;  // the average is only written, by rank 0
}

bool Trainer::writes() const { return !group_ || group_->rank() == 0; }

std::pair<int, int> Trainer::batchItems() const {
  if (!group_) return {0, opt_.batch};
  return {group_->rank() * opt_.batch, group_->size() * opt_.batch};
}

void Trainer::synchronizeGroup() {
  if (!group_ || group_->size() == 1) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> head{torch::tensor({static_cast<std::int64_t>(step_)}, torch::kLong)};
  group_->broadcast(head);
  step_ = static_cast<int>(head[0].item<std::int64_t>());
  std::vector<torch::Tensor> state;
  for (auto& p : net_->parameters()) state.push_back(p);
  for (auto& b : net_->buffers()) state.push_back(b);
  group_->broadcast(state);
  // SGD's momentum buffers: which parameters have one on rank 0, then the buffers.
  const auto params = net_->parameters();
  auto& opt_state = optimizer_->state();
  const auto keyOf = [&](std::size_t i) { return c10::guts::to_string(params[i].unsafeGetTensorImpl()); };
  const auto bufferOf = [&](std::size_t i) -> torch::Tensor {
    const auto it = opt_state.find(keyOf(i));
    if (it == opt_state.end()) return {};
    return static_cast<torch::optim::SGDParamState&>(*it->second).momentum_buffer();
  };
  auto has = torch::zeros({static_cast<std::int64_t>(params.size())}, torch::kLong);
  for (std::size_t i = 0; i < params.size(); ++i) has[i] = bufferOf(i).defined() ? 1 : 0;
  std::vector<torch::Tensor> mask{has};
  group_->broadcast(mask);
  std::vector<torch::Tensor> buffers;
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (mask[0][i].item<std::int64_t>() == 0) continue;
    torch::Tensor b = bufferOf(i);
    if (!b.defined()) {
      auto sgd = std::make_unique<torch::optim::SGDParamState>();
      b = torch::zeros_like(params[i]);
      sgd->momentum_buffer(b);
      opt_state[keyOf(i)] = std::move(sgd);
    }
    buffers.push_back(b);
  }
  group_->broadcast(buffers);
  cache_.clear();
}

}  // namespace pcl_smac::net
