// Facades in threads: 4 threads, each with 2 pcl::SMACPanopticSegmentation objects, one on a
// cloud every thread shares and one on a cloud of its own, must give exactly the labels and
// instances of the same work done sequentially. scripts/tsan.sh runs these tests under
// ThreadSanitizer (docs/hardening.md, "Threads").
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "facade_scene.h"
#include "pcl_smac/core/io/data_paths.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/pipeline/oracle_backend.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/facade_support.h"
#include "pcl_smac/smac_panoptic_segmentation.h"

namespace {

constexpr int kThreads = 4;
constexpr int kFacadesPerThread = 2;

using Labels = std::vector<std::uint32_t>;
using Facade = pcl::SMACPanopticSegmentation<pcl::PointXYZI>;
/// Configures a fresh facade for a cloud (semantics from the shipped model or an oracle).
using MakeFacade = std::function<std::unique_ptr<Facade>(const pcl_smac::Cloud::ConstPtr&, const Labels&)>;

struct Job {
  pcl_smac::Cloud::ConstPtr cloud;
  Labels truth;
};

/// Thread t's facade f runs on job 0 (the shared cloud) when f == 0, else on job 1 + t.
const Job& jobOf(const std::vector<Job>& jobs, int t, int f) { return jobs[f == 0 ? 0 : 1 + t]; }

/// Labels, then the first point index of each instance, of `scans` scans of one facade.
Labels runFacade(const MakeFacade& make, const Job& job, int scans) {
  const auto seg = make(job.cloud, job.truth);
  Labels out;
  for (int s = 0; s < scans; ++s) {
    pcl::PointCloud<pcl::PointXYZL> labelled;
    std::vector<pcl::PointIndices> instances;
    seg->segment(labelled, instances);
    EXPECT_EQ(labelled.size(), job.cloud->size());
    for (const auto& p : labelled) out.push_back(p.label);
    for (const auto& inst : instances) out.push_back(inst.indices.empty() ? 0u : inst.indices.front());
  }
  return out;
}

/// The clouds: the bundled simulated scan (shared), and one variant of it per thread.
std::vector<Job> makeJobs(std::size_t stride) {
  pcl_smac::Cloud scan;
  pcl_smac::readBin(pcl_smac::dataFile("samples/sim_hdl64.bin"), scan);
  const Labels truth = pcl_smac::readLabels(pcl_smac::dataFile("samples/sim_hdl64.label"));
  std::vector<Job> jobs;
  for (int j = 0; j <= kThreads; ++j) {
    auto cloud = std::make_shared<pcl_smac::Cloud>();
    Labels labels;
    const std::size_t step = j == 0 ? stride : stride + static_cast<std::size_t>(j);
    for (std::size_t i = static_cast<std::size_t>(j); i < scan.size(); i += step) {
      cloud->push_back(scan[i]);
      labels.push_back(truth[i]);
    }
    jobs.push_back({cloud, labels});
  }
  return jobs;
}

void expectThreadsEqualSequential(const MakeFacade& make, const std::vector<Job>& jobs, int scans) {
  std::vector<std::vector<Labels>> sequential(kThreads, std::vector<Labels>(kFacadesPerThread));
  for (int t = 0; t < kThreads; ++t)
    for (int f = 0; f < kFacadesPerThread; ++f) sequential[t][f] = runFacade(make, jobOf(jobs, t, f), scans);
  std::vector<std::vector<Labels>> threaded(kThreads, std::vector<Labels>(kFacadesPerThread));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int f = 0; f < kFacadesPerThread; ++f) threaded[t][f] = runFacade(make, jobOf(jobs, t, f), scans);
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t)
    for (int f = 0; f < kFacadesPerThread; ++f) {
      ASSERT_FALSE(sequential[t][f].empty());
      EXPECT_EQ(threaded[t][f], sequential[t][f]) << "thread " << t << ", facade " << f;
    }
  // The shared cloud gives the same labels in every thread; the own clouds differ.
  for (int t = 1; t < kThreads; ++t) EXPECT_EQ(threaded[t][0], threaded[0][0]);
  EXPECT_NE(threaded[0][1], threaded[1][1]);
}

}  // namespace

TEST(FacadeThreads, OracleFacadesInThreadsEqualTheSequentialRun) {
  const MakeFacade make = [](const pcl_smac::Cloud::ConstPtr& cloud, const Labels& truth) {
    auto seg = std::make_unique<Facade>();
    seg->setInputCloud(cloud);
    seg->setSemanticBackend(std::make_shared<pcl_smac::GroundTruthOracleBackend>(
        *cloud, truth, pcl_smac::ClassConfig::loadDefault(), pcl_smac::SensorParams::hdl64()));
    return seg;
  };
  expectThreadsEqualSequential(make, makeJobs(4), 2);
}

TEST(FacadeThreads, NetworkFacadesInThreadsEqualTheSequentialRun) {
  if (!pcl_smac::facadeHasNetwork() || pcl_smac::defaultModelPath().empty())
    GTEST_SKIP() << "this build has no network library or no shipped model";
  const MakeFacade make = [](const pcl_smac::Cloud::ConstPtr& cloud, const Labels&) {
    auto seg = std::make_unique<Facade>();
    seg->setInputCloud(cloud);
    seg->setNumberOfThreads(1);
    return seg;
  };
  expectThreadsEqualSequential(make, makeJobs(8), 1);
}
