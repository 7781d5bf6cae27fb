// Fuzzes ClassConfig::parse (SemanticKITTI class YAML): malformed text must end in
// pcl_smac::Error; a parsed table must be self-consistent under every accessor.
#include <string>

#include "fuzz_support.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/class_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pcl_smac::ClassConfig config;
  try {
    config = pcl_smac::ClassConfig::parse(text, "fuzz.yaml");
  } catch (const pcl_smac::Error& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("fuzz.yaml: ", 0) == 0);  // errors name the source
    return 0;
  }
  const int n = config.numClasses();
  FUZZ_CHECK(n >= 1 && n <= 65536);
  FUZZ_CHECK(config.thingIds().size() + config.stuffIds().size() + config.ignoredIds().size() ==
             static_cast<std::size_t>(n));
  for (int t = -1; t <= n; ++t) {
    const bool thing = config.isThing(t), stuff = config.isStuff(t), ignored = config.isIgnored(t);
    FUZZ_CHECK(int(thing) + int(stuff) + int(ignored) == 1);
    (void)config.trainName(t);
    (void)config.trainColor(t);
  }
  for (const auto& [raw, train] : config.learningMap()) {
    FUZZ_CHECK(config.toTrain(raw) == train);
    FUZZ_CHECK(train >= 0 && train < n);
  }
  FUZZ_CHECK(config.toTrain(0xFFFFFFFFu) == -1 || config.learningMap().count(0xFFFFFFFFu));
  FUZZ_CHECK(config.trainFrequencies().size() == static_cast<std::size_t>(n));
  for (const char* split : {"train", "valid", "test"}) {
    try {
      (void)config.split(split);
    } catch (const pcl_smac::Error&) {
    }
  }
  return 0;
}
