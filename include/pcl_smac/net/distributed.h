#pragma once
/// \file distributed.h
/// Data-parallel training over several processes on PyTorch's distributed engine (c10d):
/// a TCPStore rendezvous, a ProcessGroupGloo for the collectives, and a liveness watch that
/// turns a lost rank into an error naming it instead of a hang. See docs/distributed.md.

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "pcl_smac/net/smac_net.h"
#include "pcl_smac/net/training_step.h"

namespace pcl_smac::net {

/// Where and how a process joins its group.
struct DistributedOptions {
  int rank = 0;
  int world_size = 1;
  /// Rendezvous: "tcp://host:port" (rank 0 listens there, only on that address).
  std::string url;
  /// This process's address for the collectives (empty: the local interface that
  /// reaches the rendezvous host; 127.0.0.1 when that host is a loopback address).
  std::string bind_address;
  /// How long the ranks wait for each other to join.
  std::chrono::milliseconds join_timeout{600000};
  /// A rank whose heartbeat has not advanced for this long is lost.
  std::chrono::milliseconds timeout{30000};
  /// Called from the watch thread with the lost rank and the message when a rank is lost
  /// while this process waits for it; the tools print the message and exit. When empty,
  /// the waiting collective throws pcl_smac::Error with that message instead.
  std::function<void(int rank, const std::string& message)> on_lost;
};

/// "tcp://host:port" into host and port; throws pcl_smac::Error otherwise.
std::pair<std::string, int> parseTcpUrl(const std::string& url);

/// One process's membership of the group: collectives on CPU tensors. Every rank must
/// call the same collectives in the same order.
class ProcessGroup {
 public:
  /// Joins the group (blocks until every rank has joined or the timeout passed).
  explicit ProcessGroup(DistributedOptions options);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  int rank() const { return options_.rank; }
  int size() const { return options_.world_size; }

  /// In place: every tensor becomes the sum over the ranks.
  void allReduceSum(std::vector<torch::Tensor>& tensors);
  /// The tensor of every rank (same shape and type on all ranks), in rank order.
  std::vector<torch::Tensor> allGather(const torch::Tensor& tensor);
  /// In place: every tensor becomes rank `root`'s.
  void broadcast(std::vector<torch::Tensor>& tensors, int root = 0);
  void barrier();
  /// Leaves the group cleanly (every rank calls it at the end of its work).
  void finish();

 private:
  struct Impl;
  [[noreturn]] void failed(const std::exception& e);
  template <class F>
  void guarded(F&& f);
  DistributedOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// Forward + all losses of one rank's share of a data-parallel step, such that the sum of
/// the ranks' gradients equals the gradient of computeLosses on the whole batch (the
/// ranks' shares in rank order): BatchNorm statistics are synchronised over the group,
/// the pixel losses are taken over the gathered outputs of every rank (the others'
/// detached), the SMA losses are averaged over the scans of the whole batch. The terms'
/// values are those of the whole batch.
LossTerms distributedLosses(ProcessGroup& group, SmacNet& net, const Batch& batch, const torch::Tensor& class_weights,
                            const LossWeights& weights, const SmaParams& sma);

/// Sums every parameter's gradient over the group (after backward of distributedLosses).
void allReduceGradients(ProcessGroup& group, SmacNet& net);

}  // namespace pcl_smac::net
