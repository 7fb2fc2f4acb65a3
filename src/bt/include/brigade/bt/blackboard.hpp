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
#include <type_traits>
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
  /// Creates the entry (where the scoping rules put it) or returns the existing one. A key this
  /// blackboard holds itself (a SubTree literal) wins over remapping and _autoremap, as in
  /// BT.CPP. An existing entry of another strong type is an error unless one of them is a
  /// string (literals convert).
  Entry& createEntry(std::string_view key, TypeRef type);

  /// Writes `v` converted to the entry's type, creating the entry with `v`'s kind (bool,
  /// integer, double, string) as its type if needed; an existing untyped entry stays untyped
  /// (BT.CPP's set<Any>). Throws ConversionError naming the key when `v` does not convert.
  void set(std::string_view key, Value v, Time stamp = {});
  /// BT.CPP's Blackboard::set<T>: a new entry gets type T (a string: no strong type, so the
  /// first typed port or set claims it); an existing entry without a strong type is locked to T;
  /// then `v` must convert to the entry's type (else ConversionError naming the key).
  template <class T>
  void set(std::string_view key, T v) {
    constexpr bool dynamic = std::is_same_v<T, Value>;
    setTyped(key, makeValue(std::move(v)), dynamic ? TypeRef{} : typeOf<T>(), !dynamic && std::is_same_v<T, std::string>);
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
  /// The same for a write of C++ type `as` (setOutput<T>, set<T>): an entry without a strong
  /// type is locked to `as` first (null `as`: a dynamically typed write, nothing is locked).
  static void write(Entry& e, Value v, Time stamp, const TypeRef& as);

  void addSubtreeRemapping(std::string internal, std::string external);
  void enableAutoRemapping(bool on) { autoremap_ = on; }
  Ptr parent() const { return parent_; }
  Blackboard& root();

  /// Local keys, sorted (for dumps and Groot2).
  std::vector<std::string> keys() const;

 private:
  explicit Blackboard(Ptr parent) : parent_(std::move(parent)) {}
  /// set<T>'s body: `as` the written type (null: dynamic), `untyped_when_new` for strings.
  void setTyped(std::string_view key, Value v, const TypeRef& as, bool untyped_when_new);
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
