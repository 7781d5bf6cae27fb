#include "pcl_smac/core/pipeline/voting.h"

#include <algorithm>
#include <string>
#include <unordered_map>

#include "pcl_smac/core/error.h"

namespace pcl_smac {

void majorityVote(std::vector<int>& semantic, const std::vector<std::uint32_t>& instance, double min_share) {
  if (!(min_share >= 0.0 && min_share <= 1.0)) throw Error("majorityVote: min_share must be in [0, 1]");
  if (semantic.size() != instance.size())
    throw Error("majorityVote: " + std::to_string(semantic.size()) + " classes for " +
                std::to_string(instance.size()) + " instance ids");
  std::uint32_t max_id = 0;
  int max_class = 0;
  for (std::size_t i = 0; i < semantic.size(); ++i) {
    if (semantic[i] < 0) throw Error("majorityVote: negative class id");
    max_id = std::max(max_id, instance[i]);
    max_class = std::max(max_class, semantic[i]);
  }
  if (max_id == 0) return;
  const std::size_t classes = static_cast<std::size_t>(max_class) + 1;
  // Dense (instance, class) counts when small, a hash map otherwise (ids can reach 65535).
  std::vector<int> winner(max_id + 1, -1);
  std::vector<std::uint32_t> winner_count(max_id + 1, 0);
  if (static_cast<std::size_t>(max_id) * classes <= (1u << 22)) {
    std::vector<std::uint32_t> counts(static_cast<std::size_t>(max_id + 1) * classes, 0);
    for (std::size_t i = 0; i < semantic.size(); ++i)
      if (instance[i] > 0) ++counts[instance[i] * classes + semantic[i]];
    for (std::uint32_t id = 1; id <= max_id; ++id) {
      const auto* row = &counts[id * classes];
      const auto best = std::max_element(row, row + classes);  // first maximum = lowest class
      if (*best > 0) winner[id] = static_cast<int>(best - row), winner_count[id] = *best;
    }
  } else {
    std::unordered_map<std::uint64_t, std::uint32_t> counts;
    for (std::size_t i = 0; i < semantic.size(); ++i)
      if (instance[i] > 0) ++counts[static_cast<std::uint64_t>(instance[i]) * classes + semantic[i]];
    std::vector<std::uint32_t> best(max_id + 1, 0);
    for (const auto& [key, count] : counts) {
      const auto id = static_cast<std::uint32_t>(key / classes);
      const int cls = static_cast<int>(key % classes);
      if (count > best[id] || (count == best[id] && cls < winner[id])) {
        best[id] = count;
        winner[id] = cls;
      }
    }
    winner_count = best;
  }
  if (min_share > 0.0) {
    std::vector<std::uint32_t> size(max_id + 1, 0);
    for (const std::uint32_t id : instance) ++size[id];
    for (std::uint32_t id = 1; id <= max_id; ++id)
      if (winner_count[id] < min_share * size[id]) winner[id] = -1;  // a weak majority: no vote
  }
  for (std::size_t i = 0; i < semantic.size(); ++i)
    if (instance[i] > 0 && winner[instance[i]] >= 0) semantic[i] = winner[instance[i]];
}

std::size_t removeSmallInstances(std::vector<std::uint32_t>& instance, std::size_t min_points) {
  std::unordered_map<std::uint32_t, std::size_t> size;
  for (const std::uint32_t id : instance)
    if (id > 0) ++size[id];
  std::unordered_map<std::uint32_t, std::uint32_t> renumber;
  for (std::uint32_t& id : instance) {
    if (id == 0) continue;
    if (size[id] < min_points) {
      id = 0;
      continue;
    }
    auto [it, inserted] = renumber.emplace(id, static_cast<std::uint32_t>(renumber.size() + 1));
    id = it->second;
  }
  return renumber.size();
}

}  // namespace pcl_smac
