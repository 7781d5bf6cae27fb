// The limits of issue 7 beyond the point limit: the BEV grid's cell count (checked when
// the grid is built), the SMA kernel and BFS reach caps, and the memory budget of batch
// inference (fitBatchToMemory, PanopticPipeline::segmentBatch / estimateBatchBytes).
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "pcl_smac/core/bev/bev_grid.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/cluster/instance_backends.h"
#include "pcl_smac/core/pipeline/memory_budget.h"
#include "pcl_smac/core/pipeline/oracle_backend.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "test_support.h"

using namespace pcl_smac;
using pcl_smac_test::errorOf;

namespace {

// n items on a line, one per 0.5 m cell.
std::vector<float> lineOfCells(std::size_t n) {
  std::vector<float> xy;
  for (std::size_t i = 0; i < n; ++i) xy.insert(xy.end(), {0.5f * static_cast<float>(i) + 0.25f, 0.25f});
  return xy;
}

ForegroundPoints pointsOnALine(std::size_t n) {
  ForegroundPoints fg;
  for (std::size_t i = 0; i < n; ++i) {
    const float x = 0.5f * static_cast<float>(i) + 0.25f;
    fg.push(x, 0.25f, x, 0.25f, 0.0f, 1);
  }
  return fg;
}


}  // namespace

TEST(BevGridLimit, MoreOccupiedCellsThanTheLimitIsAClearError) {
  const auto xy = lineOfCells(100);
  EXPECT_EQ(BevGrid(xy, 0.5f, {}, 0, 100).cellCount(), 100u);  // exactly at the limit
  EXPECT_EQ(BevGrid(xy, 0.5f).cellCount(), 100u);               // 0 = no limit
  const std::string msg = errorOf([&] { BevGrid(xy, 0.5f, {}, 0, 99); });
  EXPECT_NE(msg.find("100 occupied cells"), std::string::npos) << msg;
  EXPECT_NE(msg.find("limit of 99"), std::string::npos) << msg;
  EXPECT_NE(msg.find("max_bev_cells"), std::string::npos) << msg;
  // Many points in few cells are within a small limit: cells are counted, not points.
  std::vector<float> crowded;
  for (int i = 0; i < 1000; ++i) crowded.insert(crowded.end(), {0.01f * (i % 40), 0.01f * (i % 7)});
  EXPECT_EQ(BevGrid(crowded, 0.5f, {}, 0, 1).cellCount(), 1u);
}

TEST(BevGridLimit, BackendsApplyInstanceParamsMaxBevCells) {
  const ForegroundPoints fg = pointsOnALine(50);
  const ClassConfig classes = ClassConfig::loadDefault();
  for (const std::string backend : {"smac", "bfs"}) {
    InstanceParams p;
    p.backend = backend;
    EXPECT_EQ(p.max_bev_cells, kDefaultMaxBevCells);
    EXPECT_EQ(makeInstanceBackend(p, classes)->cluster(fg, {}).size(), 50u) << backend;
    p.max_bev_cells = 49;
    const auto limited = makeInstanceBackend(p, classes);
    const std::string msg = errorOf([&] { limited->cluster(fg, {}); });
    EXPECT_NE(msg.find("50 occupied cells"), std::string::npos) << backend << ": " << msg;
    p.max_bev_cells = 50;
    EXPECT_EQ(makeInstanceBackend(p, classes)->cluster(fg, {}).size(), 50u) << backend;
  }
}

TEST(BevGridLimit, KernelAndBfsReachAreCapped) {
  const ClassConfig classes = ClassConfig::loadDefault();
  InstanceParams p;
  p.sma.kernel_size = kMaxSmaKernel;
  EXPECT_NO_THROW(makeInstanceBackend(p, classes));
  p.sma.kernel_size = kMaxSmaKernel + 1;
  EXPECT_NE(errorOf([&] { makeInstanceBackend(p, classes); }).find("SMA kernel size must be in [1, 63]"), std::string::npos);
  p = InstanceParams();
  p.sma.cell_size = 0.5;
  p.bfs_radius = 32.0f;  // 64 cells
  EXPECT_NO_THROW(makeInstanceBackend(p, classes));
  p.bfs_radius = 32.5f;
  for (const std::string backend : {"smac", "bfs"}) {
    p.backend = backend;
    EXPECT_NE(errorOf([&] { makeInstanceBackend(p, classes); }).find("more than 64 cells"), std::string::npos) << backend;
  }
  p.backend = "euclidean";  // the reach cap is about the BEV grid search only
  EXPECT_NO_THROW(makeInstanceBackend(p, classes));
}

TEST(BevGridLimit, PipelineYamlSetsMaxBevCells) {
  EXPECT_EQ(PanopticParams::parse("max_bev_cells: 1234\n", "p.yaml").instance.max_bev_cells, 1234u);
  EXPECT_THROW(PanopticParams::parse("max_bev_cells: many\n", "p.yaml"), Error);
  EXPECT_THROW(PanopticParams::parse("max_bev_cells: -5\n", "p.yaml"), Error);
}

TEST(MemoryBudget, LargestBatchThatFitsAndAClearRefusal) {
  const auto bytes = [](std::size_t b) { return 100 + 1000 * b; };
  EXPECT_EQ(fitBatchToMemory(8, 100000, bytes), 8u);   // everything fits
  EXPECT_EQ(fitBatchToMemory(8, 3100, bytes), 3u);     // 3100 = 100 + 3 x 1000
  EXPECT_EQ(fitBatchToMemory(8, 3099, bytes), 2u);
  EXPECT_EQ(fitBatchToMemory(1, 1100, bytes), 1u);
  const std::string msg = errorOf([&] { fitBatchToMemory(4, 1099, bytes, "one 64 x 2048 scan"); });
  EXPECT_NE(msg.find("one 64 x 2048 scan needs about"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--max-memory-mb"), std::string::npos) << msg;
  EXPECT_THROW(fitBatchToMemory(0, 1000000, bytes), Error);
  EXPECT_GT(physicalMemoryBytes(), 0u);
  EXPECT_LE(defaultBatchMemoryBytes(), physicalMemoryBytes());
}

TEST(BatchInference, SegmentBatchEqualsOneScanAtATime) {
  const ClassConfig cfg = ClassConfig::loadDefault();
  Cloud cloud;
  std::vector<std::uint32_t> labels;
  for (int i = 0; i < 3000; ++i) {
    cloud.push_back(pcl_smac_test::polarPoint(4 + (i % 97) * 0.2, (i % 360) * 1.0, -20 + (i % 23)));
    labels.push_back(i % 5 == 0 ? encodePanoptic(10, 1 + (i % 360) / 60) : 40u);
  }
  auto oracle = std::make_shared<GroundTruthOracleBackend>(cloud, labels, cfg, SensorParams::hdl64());
  const PanopticPipeline pipeline(oracle, cfg, PanopticParams());
  const PanopticResult one = pipeline.segment(cloud);
  const std::vector<PanopticResult> batch = pipeline.segmentBatch({&cloud, &cloud, &cloud});
  ASSERT_EQ(batch.size(), 3u);
  for (const auto& r : batch) {
    EXPECT_EQ(r.labels, one.labels);
    EXPECT_EQ(r.instance_count, one.instance_count);
  }
  EXPECT_TRUE(pipeline.segmentBatch({}).empty());
  // The estimate grows with the batch and the points; the oracle adds nothing of its own.
  const std::size_t e1 = pipeline.estimateBatchBytes(1, cloud.size());
  EXPECT_EQ(pipeline.estimateBatchBytes(3, cloud.size()), 3 * e1);
  EXPECT_GT(pipeline.estimateBatchBytes(1, 10 * cloud.size()), e1);
  EXPECT_GE(e1, 64u * 2048u * 48u);  // at least the range image of the HDL-64E sensor
}
