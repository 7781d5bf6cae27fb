#pragma once
/// \file group_options.h
/// The options of a tool that runs as one of several processes: --rank, --world-size and,
/// for training, the rendezvous (--dist-url tcp://host:port), each falling back to the
/// environment variables torch.distributed uses (RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT).

#include <string>

#include <boost/program_options/options_description.hpp>

namespace pcl_smac::tools {

struct GroupOptions {
  int rank = -1;        ///< -1: from $RANK, else 0
  int world_size = -1;  ///< -1: from $WORLD_SIZE, else 1
  std::string url;      ///< empty: tcp://$MASTER_ADDR:$MASTER_PORT
  std::string bind;     ///< this process's address for the collectives (empty: automatic)
  double timeout_s = 30;
};

/// Adds --rank and --world-size, and with `rendezvous` --dist-url, --dist-bind and --dist-timeout.
void addGroupOptions(boost::program_options::options_description& opts, GroupOptions& group, bool rendezvous);

/// Fills what was not given from the environment and checks it; throws UsageError.
/// With `rendezvous` and more than one process, a URL is required.
void resolveGroupOptions(GroupOptions& group, bool rendezvous);

}  // namespace pcl_smac::tools
