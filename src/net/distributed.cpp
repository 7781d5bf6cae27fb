#include "pcl_smac/net/distributed.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "pcl_smac/core/error.h"
#include "batch_norm_hook.h"
#include "listen_address.h"

namespace pcl_smac::net {

std::pair<std::string, int> parseTcpUrl(const std::string& url) {
  const std::string scheme = "tcp://";
  if (url.rfind(scheme, 0) != 0) throw Error("distributed: rendezvous URL '" + url + "' is not tcp://host:port");
  const std::string rest = url.substr(scheme.size());
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0) throw Error("distributed: rendezvous URL '" + url + "' has no host:port");
  std::string host = rest.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  int port = 0;
  try {
    std::size_t used = 0;
    port = std::stoi(rest.substr(colon + 1), &used);
    if (used != rest.size() - colon - 1) port = 0;
  } catch (const std::exception&) {
    port = 0;
  }
  if (port < 1 || port > 65535) throw Error("distributed: rendezvous URL '" + url + "' has no valid port (1-65535)");
  return {host, port};
}

namespace {
bool isLoopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}
std::string heartbeatKey(int rank) { return "pcl_smac/heartbeat/" + std::to_string(rank); }
// The first line of an exception's message (c10's carry a backtrace after it).
std::string describe(const std::exception& e) {
  const auto* c10_error = dynamic_cast<const c10::Error*>(&e);
  const std::string text = c10_error ? c10_error->what_without_backtrace() : e.what();
  return text.substr(0, std::min(text.find('\n'), std::size_t{300}));
}
}  // namespace

// The store, the Gloo group and the liveness watch: every rank adds to its heartbeat
// counter in the store four times a second and reads the others'; one whose counter stops
// for options.timeout (3 s once a collective has failed) is lost, and so is rank 0 when the
// store, which lives in rank 0's process, stops answering.
struct ProcessGroup::Impl {
  c10::intrusive_ptr<c10d::TCPStore> store;        // the group's rendezvous
  c10::intrusive_ptr<c10d::TCPStore> watch_store;  // the watch thread's own connection
  c10::intrusive_ptr<c10d::ProcessGroupGloo> gloo;
  std::thread watch;
  std::mutex mutex;
  std::condition_variable wake;
  bool stop = false;
  std::atomic<bool> collective_failed{false};
  std::atomic<int> lost{-1};
  std::string lost_message;  // under mutex
};

ProcessGroup::ProcessGroup(DistributedOptions options) : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  const int n = options_.world_size, me = options_.rank;
  if (n < 1) throw Error("distributed: the world size must be at least 1");
  if (me < 0 || me >= n) throw Error("distributed: rank " + std::to_string(me) + " is not in [0, " + std::to_string(n) + ")");
  const std::pair<std::string, int> rendezvous = parseTcpUrl(options_.url);
  const std::string host = rendezvous.first;
  const int port = rendezvous.second;
  std::string bind = options_.bind_address;
  if (bind.empty()) bind = isLoopback(host) ? "127.0.0.1" : detail::localAddressTowards(host, port);
  const auto join = [&](const char* what, auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      throw Error("distributed: rank " + std::to_string(me) + " of " + std::to_string(n) + " could not " + what +
                  " at " + options_.url + ": " + describe(e));
    }
  };
  join("join the rendezvous", [&] {
    c10d::TCPStoreOptions so;
    so.port = static_cast<std::uint16_t>(port);
    so.isServer = me == 0;
    so.numWorkers = static_cast<std::size_t>(n);
    so.waitWorkers = true;
    so.timeout = options_.join_timeout;
    if (me == 0) {
      const detail::ListenAddressScope only(host);
      impl_->store = c10::make_intrusive<c10d::TCPStore>(host, so);
    } else {
      impl_->store = c10::make_intrusive<c10d::TCPStore>(host, so);
    }
    c10d::TCPStoreOptions wo;
    wo.port = static_cast<std::uint16_t>(port);
    wo.waitWorkers = false;
    wo.timeout = options_.join_timeout;
    impl_->watch_store = c10::make_intrusive<c10d::TCPStore>(host, wo);
  });
  join("connect the Gloo group", [&] {
    // Liveness is the watch's job: a collective waits as long as a validation on rank 0 takes.
    auto go = c10d::ProcessGroupGloo::Options::create(std::chrono::hours(24));
    go->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname(bind));
    go->threads = 1;
    impl_->gloo = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, me, n, go);
  });
  impl_->watch = std::thread([this, n, me] {
    using Clock = std::chrono::steady_clock;
    Impl& s = *impl_;
    std::vector<std::int64_t> last(n, -1);
    std::vector<Clock::time_point> seen(n, Clock::now());
    std::unique_lock<std::mutex> lock(s.mutex);
    while (!s.stop && s.lost < 0) {
      int lost = -1;
      std::string why;
      lock.unlock();
      try {
        s.watch_store->add(heartbeatKey(me), 1);
        const auto now = Clock::now();
        const auto limit = s.collective_failed ? std::chrono::milliseconds(3000) : options_.timeout;
        for (int r = 0; r < n && lost < 0; ++r) {
          if (r == me) continue;
          const std::int64_t v = s.watch_store->add(heartbeatKey(r), 0);
          if (v != last[r]) {
            last[r] = v;
            seen[r] = now;
          } else if (now - seen[r] > limit) {
            lost = r;
            why = "no heartbeat for " +
                  std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(now - seen[r]).count() / 1000.0)
                      .substr(0, 4) +
                  " s";
          }
        }
      } catch (const std::exception& e) {
        if (me != 0) {
          lost = 0;
          why = "the rendezvous store it holds stopped answering (" + describe(e) + ")";
        }
      }
      lock.lock();
      if (lost >= 0 && !s.stop) {
        s.lost_message = "distributed: rank " + std::to_string(lost) + " of " + std::to_string(n) +
                         " is lost (" + why + "); rank " + std::to_string(me) + " stops";
        s.lost = lost;
        const std::string message = s.lost_message;
        lock.unlock();
        if (options_.on_lost) options_.on_lost(lost, message);
        s.wake.notify_all();
        return;
      }
      s.wake.wait_for(lock, std::chrono::milliseconds(250));
    }
  });
}

ProcessGroup::~ProcessGroup() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->stop = true;
  }
  impl_->wake.notify_all();
  if (impl_->watch.joinable()) impl_->watch.join();
}

void ProcessGroup::failed(const std::exception& e) {
  impl_->collective_failed = true;
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->wake.notify_all();
  // The watch names the lost rank within a few seconds (or the store's failure at once).
  impl_->wake.wait_for(lock, options_.timeout + std::chrono::seconds(5), [this] { return impl_->lost >= 0; });
  if (impl_->lost >= 0) throw Error(impl_->lost_message);
  throw Error("distributed: rank " + std::to_string(options_.rank) + ": a collective failed: " +
              describe(e));
}

template <class F>
void ProcessGroup::guarded(F&& f) {
  if (impl_->lost >= 0) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    throw Error(impl_->lost_message);
  }
  try {
    f();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    failed(e);
  }
}

namespace {
// The tensors of one dtype flattened into one contiguous buffer, and back.
struct Packed {
  std::vector<std::size_t> members;
  torch::Tensor buffer;
};

std::vector<Packed> pack(const std::vector<torch::Tensor>& tensors) {
  std::map<int, Packed> by_type;
  for (std::size_t i = 0; i < tensors.size(); ++i) by_type[static_cast<int>(tensors[i].scalar_type())].members.push_back(i);
  std::vector<Packed> out;
  for (auto& [type, p] : by_type) {
    std::vector<torch::Tensor> flat;
    for (const std::size_t i : p.members) flat.push_back(tensors[i].detach().reshape({-1}));
    p.buffer = torch::cat(flat).contiguous();
    out.push_back(std::move(p));
  }
  return out;
}

void unpack(const std::vector<Packed>& packed, std::vector<torch::Tensor>& tensors) {
  torch::NoGradGuard no_grad;
  for (const Packed& p : packed) {
    std::int64_t offset = 0;
    for (const std::size_t i : p.members) {
      const std::int64_t n = tensors[i].numel();
      tensors[i].detach().copy_(p.buffer.narrow(0, offset, n).view(tensors[i].sizes()));
      offset += n;
    }
  }
}
}  // namespace

void ProcessGroup::allReduceSum(std::vector<torch::Tensor>& tensors) {
  if (size() == 1 || tensors.empty()) return;
  auto packed = pack(tensors);
  guarded([&] {
    for (auto& p : packed) {
      std::vector<at::Tensor> one{p.buffer};
      impl_->gloo->allreduce(one)->wait();
    }
  });
  unpack(packed, tensors);
}

void ProcessGroup::broadcast(std::vector<torch::Tensor>& tensors, int root) {
  if (size() == 1 || tensors.empty()) return;
  auto packed = pack(tensors);
  guarded([&] {
    for (auto& p : packed) {
      std::vector<at::Tensor> one{p.buffer};
      c10d::BroadcastOptions bo;
      bo.rootRank = root;
      impl_->gloo->broadcast(one, bo)->wait();
    }
  });
  unpack(packed, tensors);
}

std::vector<torch::Tensor> ProcessGroup::allGather(const torch::Tensor& tensor) {
  if (size() == 1) return {tensor};
  const torch::Tensor mine = tensor.detach().contiguous();
  std::vector<std::vector<at::Tensor>> outputs(1);
  for (int r = 0; r < size(); ++r) outputs[0].push_back(torch::empty_like(mine));
  std::vector<at::Tensor> inputs{mine};
  guarded([&] { impl_->gloo->allgather(outputs, inputs)->wait(); });
  return outputs[0];
}

void ProcessGroup::barrier() {
  if (size() == 1) return;
  guarded([&] { impl_->gloo->barrier()->wait(); });
}

void ProcessGroup::finish() {
  // Nobody's watch may still read the store when rank 0, its host, leaves: stop every
  // watch between two barriers.
  barrier();
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->stop = true;
  }
  impl_->wake.notify_all();
  if (impl_->watch.joinable()) impl_->watch.join();
  barrier();
}

// ---------------------------------------------------------------------------------------
// Synchronised BatchNorm: the statistics over the whole group's batch (two all-reduces in
// double: the sum, then the squared deviations from the global mean), and the backward
// pass of BatchNorm with the two sums it needs all-reduced as well.
namespace {

struct SyncBatchNorm : public torch::autograd::Function<SyncBatchNorm> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& weight, const torch::Tensor& bias, const torch::Tensor& mean,
                               const torch::Tensor& invstd, std::int64_t group, double count) {
    const int64_t C = x.size(1);
    const auto xhat = ((x.to(torch::kDouble) - mean.view({1, C, 1, 1})) * invstd.view({1, C, 1, 1})).to(x.scalar_type());
    ctx->save_for_backward({xhat, weight, invstd});
    ctx->saved_data["group"] = group;
    ctx->saved_data["count"] = count;
    return xhat * weight.view({1, C, 1, 1}) + bias.view({1, C, 1, 1});
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const auto& xhat = saved[0];
    const auto& weight = saved[1];
    const auto& invstd = saved[2];
    auto* group = reinterpret_cast<ProcessGroup*>(ctx->saved_data["group"].toInt());
    const double count = ctx->saved_data["count"].toDouble();
    const auto dy = grads[0];
    const int64_t C = dy.size(1);
    const auto dyd = dy.to(torch::kDouble);
    const auto sum_dy = dyd.sum({0, 2, 3});
    const auto sum_dy_xhat = (dyd * xhat.to(torch::kDouble)).sum({0, 2, 3});
    const auto grad_weight = sum_dy_xhat.to(weight.scalar_type());  // this rank's share
    const auto grad_bias = sum_dy.to(weight.scalar_type());
    std::vector<torch::Tensor> sums{sum_dy.clone(), sum_dy_xhat.clone()};
    group->allReduceSum(sums);
    const auto scale = (weight.to(torch::kDouble) * invstd).view({1, C, 1, 1});
    const auto dx = (scale * (dyd - (sums[0] / count).view({1, C, 1, 1}) -
                              xhat.to(torch::kDouble) * (sums[1] / count).view({1, C, 1, 1})))
                        .to(dy.scalar_type());
    return {dx, grad_weight, grad_bias, torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

torch::Tensor syncBatchNorm(void* context, torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x) {
  auto& group = *static_cast<ProcessGroup*>(context);
  const int64_t C = x.size(1);
  torch::Tensor mean, var;
  double count = 0;
  {
    torch::NoGradGuard no_grad;
    const auto xd = x.to(torch::kDouble);
    std::vector<torch::Tensor> s{xd.sum({0, 2, 3}), torch::full({1}, static_cast<double>(x.numel() / C), torch::kDouble)};
    group.allReduceSum(s);
    count = s[1].item<double>();
    mean = s[0] / count;
    std::vector<torch::Tensor> v{(xd - mean.view({1, C, 1, 1})).square().sum({0, 2, 3})};
    group.allReduceSum(v);
    var = v[0] / count;
    const double m = bn.options.momentum().value_or(0.1);
    bn.running_mean.mul_(1 - m).add_(mean.to(bn.running_mean.scalar_type()), m);
    bn.running_var.mul_(1 - m).add_((var * (count / std::max(1.0, count - 1))).to(bn.running_var.scalar_type()), m);
    bn.num_batches_tracked.add_(1);
  }
  const auto invstd = (var + bn.options.eps()).rsqrt();
  return SyncBatchNorm::apply(x, bn.weight, bn.bias, mean, invstd, reinterpret_cast<std::int64_t>(&group), count);
}

struct SyncBatchNormScope {
  explicit SyncBatchNormScope(ProcessGroup& g) : previous(detail::setBatchNormOverride({&syncBatchNorm, &g})) {}
  ~SyncBatchNormScope() { detail::setBatchNormOverride(previous); }
  detail::BatchNormOverride previous;
};

// The rank-ordered concatenation of every rank's `local`, this rank's part live.
torch::Tensor gathered(ProcessGroup& group, const torch::Tensor& local) {
  std::vector<torch::Tensor> all = group.allGather(local);
  all[static_cast<std::size_t>(group.rank())] = local;
  return torch::cat(all, 0);
}
}  // namespace

LossTerms distributedLosses(ProcessGroup& group, SmacNet& net, const Batch& batch, const torch::Tensor& class_weights,
                            const LossWeights& w, const SmaParams& sma) {
  NetOutput out;
  {
    const SyncBatchNormScope sync(group);
    out = net->forward(batch.input, batch.geometry);
  }
  const auto logits = gathered(group, out.logits);
  const auto offsets = gathered(group, out.offsets);
  const auto semantic = gathered(group, batch.semantic);
  const auto instance = gathered(group, batch.instance);
  const auto offset_target = gathered(group, batch.offset);
  LossTerms t;
  t.wce = weightedCrossEntropy(logits, semantic, class_weights);
  t.lovasz = lovaszSoftmax(logits, semantic);
  t.tv = totalVariation(logits, semantic);
  t.offset = offsetL2(offsets, offset_target, instance > 0);
  // SMA's losses are per scan: this rank's scans, over the number of scans of the whole
  // batch that have instances (the single-process mean), valued as the whole batch's mean.
  const auto zero = out.offsets.sum() * 0.0;
  torch::Tensor repel = zero, attract = zero;
  double scans = 0;
  for (const auto& s : smaOnThings(net, out, batch, sma)) {
    if (s.instance.numel() == 0) continue;
    repel = repel + repelLoss(s);
    attract = attract + attractLoss(s);
    scans += 1;
  }
  // Copies: the all-reduce writes into them, and in float64 `to` would return the loss itself
  // (repel and attract are one tensor when this rank has no scan with instances).
  const auto copyOf = [](const torch::Tensor& t) {
    return t.detach().to(torch::kDouble, /*non_blocking=*/false, /*copy=*/true).reshape({1});
  };
  std::vector<torch::Tensor> sums{copyOf(repel), copyOf(attract), torch::full({1}, scans, torch::kDouble)};
  group.allReduceSum(sums);
  const double all_scans = sums[2].item<double>();
  const auto shareOf = [&](const torch::Tensor& local, const torch::Tensor& total) {
    if (all_scans == 0) return zero;
    const auto mine = local / all_scans;
    return mine + ((total.to(mine.scalar_type()).reshape({}) / all_scans) - mine).detach();
  };
  t.repel = shareOf(repel, sums[0]);
  t.attract = shareOf(attract, sums[1]);
  t.total = w.wce * t.wce + w.lovasz * t.lovasz + w.tv * t.tv + w.offset * t.offset + w.repel * t.repel +
            w.attract * t.attract;
  return t;
}

void allReduceGradients(ProcessGroup& group, SmacNet& net) {
  std::vector<torch::Tensor> grads;
  for (auto& p : net->parameters())
    if (p.grad().defined()) grads.push_back(p.grad());
  group.allReduceSum(grads);
}

}  // namespace pcl_smac::net
