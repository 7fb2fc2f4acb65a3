#pragma once
// The blackboard: typed entries shared by the nodes of a tree, with BT.CPP's scoping rules.
//
// Each SubTree gets its own blackboard whose parent is the caller's. A key the subtree remaps
// ({internal} -> {external}) and, with `_autoremap`, any key not starting with '_' resolve in the
// parent; a key starting with '@' always means the root blackboard. Entries are never removed
// while a tree exists, so nodes and scripts keep pointers to them instead of looking keys up on
// every tick.

#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "brigade/bt/value.hpp"
#include "brigade/core/time.hpp"

namespace brigade::bt {

class Blackboard : public std::enable_shared_from_this<Blackboard> {
 public:
  using Ptr = std::shared_ptr<Blackboard>;

  struct Entry {
    Value value;
    TypeRef type;
    std::uint64_t sequence_id = 0;  ///< incremented on every write
    Time stamp;                     ///< tree time of the last write
  };

  static Ptr create(Ptr parent = nullptr) { return Ptr(new Blackboard(std::move(parent))); }

  /// The entry for `key` here or where the scoping rules send it; null when there is none.
  Entry* getEntry(std::string_view key);
  const Entry* getEntry(std::string_view key) const { return const_cast<Blackboard*>(this)->getEntry(key); }
  /// Creates the entry (where the scoping rules put it) or returns the existing one. An existing
  /// entry of another strong type is an error unless one of them is a string (literals convert).
  Entry& createEntry(std::string_view key, TypeRef type);

  /// Writes `v` converted to the entry's type (creating the entry with `v`'s type if needed).
  void set(std::string_view key, Value v, Time stamp = {});
  template <class T>
  void set(std::string_view key, T v) {
    Entry* e = getEntry(key);
    if (!e) e = &createEntry(key, typeOf<T>());
    write(*e, makeValue(std::move(v)), {});
  }
  /// The value of `key` as T, or nullopt when there is no such entry or it is empty.
  template <class T>
  std::optional<T> get(std::string_view key) const {
    const Entry* e = getEntry(key);
    if (!e || e->value.empty()) return std::nullopt;
    return valueAs<T>(e->value);
  }

  /// Stores `v` in `e`, converted to its type; throws ConversionError naming nothing (callers add
  /// the key and node).
  static void write(Entry& e, Value v, Time stamp);

  void addSubtreeRemapping(std::string internal, std::string external);
  void enableAutoRemapping(bool on) { autoremap_ = on; }
  Ptr parent() const { return parent_; }
  Blackboard& root();

  /// Local keys, sorted (for dumps and Groot2).
  std::vector<std::string> keys() const;

 private:
  explicit Blackboard(Ptr parent) : parent_(std::move(parent)) {}
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::unordered_map<std::string, std::unique_ptr<Entry>, Hash, std::equal_to<>> storage_;
  std::unordered_map<std::string, std::string, Hash, std::equal_to<>> internal_to_external_;
  Ptr parent_;
  bool autoremap_ = false;
};

}  // namespace brigade::bt
