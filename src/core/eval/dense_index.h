#pragma once
// Private to the core library: an open-addressing hash table that numbers 64-bit keys
// 0, 1, 2, ... in the order they are first seen. The panoptic evaluator uses it for its
// per-scan segment and segment-pair tables; clear() keeps the capacity, so a long run
// allocates only while the largest scan so far grows.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl_smac::detail {

class DenseIndex {
 public:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;

  DenseIndex() { reserveSlots(1024); }

  /// Dense id of `key`; a new key gets the next id and sets `inserted`.
  std::uint32_t insert(std::uint64_t key, bool& inserted) {
    std::size_t slot = home(key);
    while (true) {
      const std::uint32_t id = slot_ids_[slot];
      if (id == kEmpty) break;
      if (slot_keys_[slot] == key) {
        inserted = false;
        return id;
      }
      slot = (slot + 1) & mask_;
    }
    const auto id = static_cast<std::uint32_t>(keys_by_id_.size());
    slot_keys_[slot] = key;
    slot_ids_[slot] = id;
    keys_by_id_.push_back(key);
    inserted = true;
    if (2 * keys_by_id_.size() > slot_ids_.size()) reserveSlots(2 * slot_ids_.size());
    return id;
  }

  std::size_t size() const { return keys_by_id_.size(); }
  std::uint64_t key(std::uint32_t id) const { return keys_by_id_[id]; }

  /// Forgets every key (capacity kept).
  void clear() {
    if (keys_by_id_.empty()) return;
    for (std::uint64_t k : keys_by_id_) {
      std::size_t slot = home(k);
      while (slot_keys_[slot] != k || slot_ids_[slot] == kEmpty) slot = (slot + 1) & mask_;
      slot_ids_[slot] = kEmpty;
    }
    // The search above skips slots already freed, so it still finds every later key
    // even though freeing breaks probe chains; every entry goes, so the table ends empty.
    keys_by_id_.clear();
  }

 private:
  std::size_t home(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }

  void reserveSlots(std::size_t slots) {  // slots: a power of two
    slot_keys_.assign(slots, 0);
    slot_ids_.assign(slots, kEmpty);
    mask_ = slots - 1;
    shift_ = 64;
    for (std::size_t s = slots; s > 1; s >>= 1) --shift_;
    for (std::uint32_t id = 0; id < keys_by_id_.size(); ++id) {
      std::size_t slot = home(keys_by_id_[id]);
      while (slot_ids_[slot] != kEmpty) slot = (slot + 1) & mask_;
      slot_keys_[slot] = keys_by_id_[id];
      slot_ids_[slot] = id;
    }
  }

  std::vector<std::uint64_t> slot_keys_;
  std::vector<std::uint32_t> slot_ids_;
  std::vector<std::uint64_t> keys_by_id_;
  std::size_t mask_ = 0;
  int shift_ = 64;
};

}  // namespace pcl_smac::detail
