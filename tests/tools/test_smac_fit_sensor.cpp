// Runs the built smac_fit_sensor: a sensor fitted from scans simulated with a known fitted
// sensor recovers it, its file drives the simulator, and bad input names the file.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pcl_smac/core/range/sensor.h"
#include "test_support.h"
#include "tools/tool_runner.h"

namespace fs = std::filesystem;
using namespace pcl_smac;
using pcl_smac_test::ScratchDir;
using pcl_smac_test::runTool;

TEST(SmacFitSensor, RecoversTheSensorOfSimulatedScans) {
  ScratchDir dir;
  // The shipped fitted HDL-64E simulates the scans (labelled, so the transfer is fitted too;
  // not deskewed, so the lasers are exactly the file's: deskewing moves the points of the
  // lowest lasers by up to 0.2 deg and their azimuth steps by 1 %).
  const auto sim = runTool("smac_simulate", {"--out", dir.file("sim"), "--sequences", "00", "--scans", "3", "--seed", "3",
                                             "--sensor", "hdl64", "--threads", "2"});
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string out = dir.file("fitted.yaml");
  const auto fit = runTool("smac_fit_sensor", {"--labelled", dir.file("sim"), "--sim-scans", "2", "--out", out});
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  EXPECT_NE(fit.output.find("wrote " + out), std::string::npos) << fit.output;
  const SensorParams truth = SensorParams::preset("hdl64");
  const SensorParams s = SensorParams::load(out);
  ASSERT_EQ(s.lasers.size(), 64u);
  // Elevation and origin height trade against each other where a laser sees one range (the
  // lowest lasers see the ground only): compare the elevation seen at the range the laser
  // mostly sees, the ground's for lasers that look down steeply, else 20 m.
  const auto seen = [](const LaserGeometry& g, double range) {
    return g.elevation_deg + 180.0 / M_PI * g.origin_z / range;
  };
  for (std::size_t l = 0; l < 64; l += 7) {
    const double down = -truth.lasers[l].elevation_deg * M_PI / 180.0;
    const double range = down > 0.1 ? truth.mount_height / std::sin(down) : 20.0;
    EXPECT_NEAR(seen(s.lasers[l], range), seen(truth.lasers[l], range), 0.15) << l;
    EXPECT_NEAR(s.lasers[l].firings, truth.lasers[l].firings, 3) << l;
    EXPECT_EQ(s.lasers[l].sector_drop.size(), 32u);
  }
  EXPECT_FALSE(s.remission_transfer.empty());
  EXPECT_TRUE(s.remission_by_range.empty());  // only with --remission-by-range
  EXPECT_EQ(s.drop_run_length, 1.0);           // only with --drop-runs
  EXPECT_EQ(s.remission_parity, 0.0);          // only with --parity
  // The shipped sensor's lasers differ in sensitivity: the fit reads their gains back.
  double agree = 0.0;
  for (std::size_t l = 0; l < 64; ++l) agree += (s.lasers[l].remission_gain > 1.0) == (truth.lasers[l].remission_gain > 1.0);
  EXPECT_GT(agree, 52.0);
  // Without --range-noise the file keeps the base's range noise, which the shipped sensor shares.
  EXPECT_EQ(s.range_noise_std, SensorParams::preset("hdl64-spec").range_noise_std);
  EXPECT_NE(fit.output.find("range_noise_std stays the base's"), std::string::npos) << fit.output;
  const auto runs = runTool("smac_fit_sensor", {"--scans", dir.file("sim"), "--sim-scans", "1", "--drop-runs", "--parity",
                                                "--range-noise", "--out", dir.file("runs.yaml")});
  ASSERT_EQ(runs.exit_code, 0) << runs.output;
  // The scans were simulated with the shipped sensor's range noise: the fit reads it back, a
  // little above (the near surfaces' own curvature adds to it).
  const double noise = SensorParams::load(dir.file("runs.yaml")).range_noise_std;
  EXPECT_GT(noise, truth.range_noise_std * 0.95);
  EXPECT_LT(noise, truth.range_noise_std * 1.4);
  EXPECT_NE(runs.output.find("m (range_noise_std)"), std::string::npos) << runs.output;
  EXPECT_GT(SensorParams::load(dir.file("runs.yaml")).drop_run_length, 1.0);
  EXPECT_NE(runs.output.find("(remission_parity)"), std::string::npos) << runs.output;
  EXPECT_NE(runs.output.find("returns per run (drop_run_length)"), std::string::npos) << runs.output;
  // The fitted file drives the simulator.
  const auto again = runTool("smac_simulate", {"--out", dir.file("sim2"), "--sequences", "00", "--scans", "1", "--seed",
                                               "4", "--sensor", out, "--threads", "1"});
  EXPECT_EQ(again.exit_code, 0) << again.output;
}

TEST(SmacFitSensor, FitsTheRemissionFallOffWithRange) {
  ScratchDir dir;
  // Scans of the shipped HDL-64E with a known fall-off: halved and half of them zeroed from 35 m.
  SensorParams truth = SensorParams::preset("hdl64");
  truth.remission_by_range = {{30.0, 1.0, 0.0}, {35.0, 0.5, 0.5}};
  writeSensorFile(dir.file("truth.yaml"), truth);
  const auto sim = runTool("smac_simulate", {"--out", dir.file("sim"), "--sequences", "00", "--scans", "4", "--seed", "3",
                                             "--sensor", dir.file("truth.yaml"), "--threads", "2"});
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string out = dir.file("fitted.yaml");
  const auto fit = runTool("smac_fit_sensor",
                           {"--labelled", dir.file("sim"), "--sim-scans", "3", "--remission-by-range", "--out", out});
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  const SensorParams s = SensorParams::load(out);
  ASSERT_FALSE(s.remission_by_range.empty());
  int far_rows = 0;
  for (const RemissionRangeRow& row : s.remission_by_range) {
    if (row.range < 25.0) {  // inside the transfer's range: no fall-off by construction
      EXPECT_EQ(row.gain, 1.0) << row.range;
      EXPECT_EQ(row.zero, 0.0) << row.range;
    }
    if (row.range > 37.0) {
      ++far_rows;
      EXPECT_NEAR(row.gain, 0.5, 0.15) << row.range;
      EXPECT_NEAR(row.zero, 0.5, 0.15) << row.range;
    }
  }
  EXPECT_GT(far_rows, 0);
  // Without labelled frames there is nothing to fit it from.
  const auto refused = runTool("smac_fit_sensor", {"--scans", dir.file("sim"), "--remission-by-range", "--out", dir.file("x.yaml")});
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--labelled"), std::string::npos) << refused.output;
}

TEST(SmacFitSensor, RefusesScansNotInLaserOrderAndBadRoots) {
  ScratchDir dir;
  fs::create_directories(dir.file("shuffled"));
  {
    // Points in no laser order: one run, not 64.
    std::ofstream bin(dir.file("shuffled/000000.bin"), std::ios::binary);
    for (int i = 0; i < 5000; ++i) {
      const float p[4] = {10.0f * ((i * 7919) % 13 - 6), 3.0f * ((i * 104729) % 11 - 5), -1.0f, 0.2f};
      bin.write(reinterpret_cast<const char*>(p), sizeof p);
    }
  }
  const std::string out = dir.file("s.yaml");
  auto r = runTool("smac_fit_sensor", {"--scans", dir.file("shuffled"), "--out", out});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("laser runs"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = runTool("smac_fit_sensor", {"--scans", dir.file("missing"), "--out", out});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(dir.file("missing")), std::string::npos) << r.output;
  r = runTool("smac_fit_sensor", {"--scans", dir.file("shuffled")});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
}
