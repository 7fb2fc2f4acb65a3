#pragma once
// The open list of the grid searches: a 4-ary min-heap of (key, index) entries.
// Four children share a cache line (16-byte entries), so a pop touches half the lines of a binary
// heap's; on the arena's 3D queries the open list holds about a million entries.

#include <cstdint>
#include <vector>

namespace brigade::planning {

class OpenList {
 public:
  struct Entry {
    std::uint64_t key;  ///< smaller first
    std::uint32_t index;
  };

  bool empty() const { return entries_.empty(); }
  std::size_t size() const { return entries_.size(); }
  void clear() { entries_.clear(); }

  void push(Entry e) {
    std::size_t i = entries_.size();
    entries_.push_back(e);
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (entries_[parent].key <= e.key) break;
      entries_[i] = entries_[parent];
      i = parent;
    }
    entries_[i] = e;
  }

  /// Removes and returns the entry with the smallest key (ties: any).
  Entry pop() {
    const Entry top = entries_.front();
    const Entry last = entries_.back();
    entries_.pop_back();
    const std::size_t n = entries_.size();
    if (n == 0) return top;
    std::size_t i = 0;
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t end = first + 4 < n ? first + 4 : n;
      for (std::size_t c = first + 1; c < end; ++c)
        if (entries_[c].key < entries_[best].key) best = c;
      if (last.key <= entries_[best].key) break;
      entries_[i] = entries_[best];
      i = best;
    }
    entries_[i] = last;
    return top;
  }

 private:
  std::vector<Entry> entries_;
};

}  // namespace brigade::planning
