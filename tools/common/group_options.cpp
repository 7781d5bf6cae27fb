#include "group_options.h"

#include <cstdlib>

#include <boost/program_options.hpp>

#include "tool_main.h"

namespace po = boost::program_options;

namespace pcl_smac::tools {
namespace {
int fromEnvironment(const char* name, int fallback) {
  const char* text = std::getenv(name);
  if (!text || !*text) return fallback;
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (*end != '\0' || v < 0 || v > 1000000) throw UsageError{std::string("$") + name + " = '" + text + "' is not a count"};
  return static_cast<int>(v);
}
}  // namespace

void addGroupOptions(po::options_description& opts, GroupOptions& group, bool rendezvous) {
  opts.add_options()("rank", po::value(&group.rank), "this process's rank in [0, world size) (default: $RANK, else 0)")
      ("world-size", po::value(&group.world_size), "number of processes (default: $WORLD_SIZE, else 1)");
  if (!rendezvous) return;
  opts.add_options()("dist-url", po::value(&group.url),
                     "rendezvous tcp://host:port, where rank 0 listens (default: tcp://$MASTER_ADDR:$MASTER_PORT)")
      ("dist-bind", po::value(&group.bind), "this process's address for the collectives (default: the interface that reaches the rendezvous host)")
      ("dist-timeout", po::value(&group.timeout_s)->default_value(30), "seconds without a heartbeat after which a rank is lost");
}

void resolveGroupOptions(GroupOptions& group, bool rendezvous) {
  if (group.rank < 0) group.rank = fromEnvironment("RANK", 0);
  if (group.world_size < 0) group.world_size = fromEnvironment("WORLD_SIZE", 1);
  if (group.world_size < 1) throw UsageError{"--world-size must be at least 1"};
  if (group.rank >= group.world_size)
    throw UsageError{"--rank " + std::to_string(group.rank) + " is not below --world-size " + std::to_string(group.world_size)};
  if (!rendezvous || group.world_size == 1) return;
  if (!(group.timeout_s > 0 && group.timeout_s <= 3600)) throw UsageError{"--dist-timeout must be in (0, 3600] seconds"};
  if (group.url.empty()) {
    const char* addr = std::getenv("MASTER_ADDR");
    const char* port = std::getenv("MASTER_PORT");
    if (!addr || !*addr || !port || !*port)
      throw UsageError{"more than one process needs --dist-url tcp://host:port (or $MASTER_ADDR and $MASTER_PORT)"};
    group.url = std::string("tcp://") + addr + ":" + port;
  }
}

}  // namespace pcl_smac::tools
