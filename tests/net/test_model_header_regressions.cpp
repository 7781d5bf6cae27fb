// Model headers from fuzz/regressions/fuzz_model_file/ (the shipped model's header with one
// field broken: repeated, trailing garbage, a sign or an exponent in an unsigned field, values
// that are not numbers, not finite or not positive): each must be refused with exactly
// pcl_smac::Error naming the file, before LibTorch sees any weights.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/net/model_io.h"
#include "test_support.h"

TEST(ModelHeaderRegressions, EveryBrokenFieldIsRefusedNamingTheFile) {
  const std::filesystem::path dir = std::filesystem::path(PCL_SMAC_SOURCE_DIR) / "fuzz/regressions/fuzz_model_file";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string path = entry.path().string();
    const std::string msg = pcl_smac_test::errorOf([&] { pcl_smac::net::readModel(path, 20); });
    EXPECT_EQ(msg.rfind(path + ": model header", 0) == 0 || msg.rfind(path + ": header field", 0) == 0, true)
        << path << ": '" << msg << "'";
    ++n;
  }
  EXPECT_GE(n, 10);
}
