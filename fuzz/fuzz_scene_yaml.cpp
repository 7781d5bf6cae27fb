// Fuzzes SceneParams::load (simulator scene files): malformed files end in pcl_smac::Error
// naming the file; accepted knobs validate and survive writeSceneFile / load unchanged.
#include "fuzz_support.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/sim/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pcl_smac_fuzz::ScratchFile file(".yaml"), copy(".copy.yaml");
  const std::string& path = file.write(data, size);
  pcl_smac::sim::SceneParams params;
  try {
    params = pcl_smac::sim::SceneParams::load(path);
  } catch (const pcl_smac::Error& e) {
    FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);
    return 0;
  }
  params.validate();  // must not throw for knobs load() accepted
  // Written and read back, the knobs are the same (17 significant digits).
  const std::string& copy_path = copy.write(nullptr, 0);
  pcl_smac::sim::writeSceneFile(copy_path, params);
  const pcl_smac::sim::SceneParams back = pcl_smac::sim::SceneParams::load(copy_path);
  FUZZ_CHECK(back.thing_density == params.thing_density && back.vegetation == params.vegetation &&
             back.extent == params.extent && back.stuff_remission_speckle == params.stuff_remission_speckle &&
             back.sidewalk_remission_speckle == params.sidewalk_remission_speckle &&
             back.remission_speckle_scale == params.remission_speckle_scale && back.backdrop == params.backdrop &&
             back.facade_relief == params.facade_relief);
  return 0;
}
