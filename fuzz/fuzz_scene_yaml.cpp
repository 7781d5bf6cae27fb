// Fuzzes SceneParams::load (simulator scene files): malformed files end in pcl_smac::Error
// naming the file; accepted knobs validate and every one survives writeSceneFile / load unchanged.
#include "fuzz_support.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/read_file.h"
#include "pcl_smac/sim/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pcl_smac_fuzz::ScratchFile file(".yaml"), first(".first.yaml"), second(".second.yaml");
  const std::string& path = file.write(data, size);
  pcl_smac::sim::SceneParams params;
  try {
    params = pcl_smac::sim::SceneParams::load(path);
  } catch (const pcl_smac::Error& e) {
    FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);
    return 0;
  }
  params.validate();  // must not throw for knobs load() accepted
  // Written, read back and written again, the text is the same: every knob of the table survives
  // (17 significant digits), not only the ones a comparison would name.
  const std::string& first_path = first.write(nullptr, 0);
  pcl_smac::sim::writeSceneFile(first_path, params);
  const pcl_smac::sim::SceneParams back = pcl_smac::sim::SceneParams::load(first_path);
  const std::string& second_path = second.write(nullptr, 0);
  pcl_smac::sim::writeSceneFile(second_path, back);
  FUZZ_CHECK(pcl_smac::readWholeFile(first_path, "scene file") == pcl_smac::readWholeFile(second_path, "scene file"));
  return 0;
}
