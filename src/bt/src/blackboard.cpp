#include "brigade/bt/blackboard.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace brigade::bt {

namespace {
bool isPrivateKey(std::string_view key) { return !key.empty() && key.front() == '_'; }
}  // namespace

Blackboard& Blackboard::root() {
  Blackboard* b = this;
  while (b->parent_) b = b->parent_.get();
  return *b;
}

Blackboard::Entry* Blackboard::getEntry(std::string_view key) {
  if (!key.empty() && key.front() == '@') return root().getEntry(key.substr(1));
  if (auto it = storage_.find(key); it != storage_.end()) return it->second.get();
  if (parent_) {
    if (auto it = internal_to_external_.find(key); it != internal_to_external_.end()) return parent_->getEntry(it->second);
    if (autoremap_ && !isPrivateKey(key)) return parent_->getEntry(key);
  }
  return nullptr;
}

Blackboard::Entry& Blackboard::createEntry(std::string_view key, TypeRef type) {
  if (!key.empty() && key.front() == '@') return root().createEntry(key.substr(1), std::move(type));
  // Local entries first (as getEntry and BT.CPP's createEntryImpl): a SubTree literal stored
  // here must not be shadowed by the parent's entry of the same name under _autoremap.
  auto it = storage_.find(key);
  if (it == storage_.end() && parent_) {
    if (auto r = internal_to_external_.find(key); r != internal_to_external_.end()) return parent_->createEntry(r->second, std::move(type));
    if (autoremap_ && !isPrivateKey(key)) return parent_->createEntry(key, std::move(type));
  }
  if (it != storage_.end()) {
    Entry& e = *it->second;
    const bool both_strong = e.type && e.type->strongly_typed && type && type->strongly_typed;
    if (both_strong && e.type->name != type->name) {
      // A string entry may be read by any typed port (BT.CPP converts from the string); a
      // weakly typed entry takes the first strong type that claims it.
      if (e.type->name == "std::string") return e;
      throw Error(fmt::format("the blackboard entry [{}] was created with type [{}] and is used here with type [{}]", key, e.type->name, type->name));
    }
    if ((!e.type || !e.type->strongly_typed) && type && type->strongly_typed) {
      e.type = type;
      if (!e.value.empty()) e.value = type->coerce(e.value);
    }
    return e;
  }
  auto entry = std::make_unique<Entry>();
  entry->type = type ? std::move(type) : anyType();
  Entry& ref = *entry;
  storage_.emplace(std::string(key), std::move(entry));
  return ref;
}

void Blackboard::write(Entry& e, Value v, Time stamp) {
  e.value = e.type ? e.type->coerce(v) : std::move(v);
  ++e.sequence_id;
  e.stamp = stamp;
}

void Blackboard::write(Entry& e, Value v, Time stamp, const TypeRef& as) {
  // BT.CPP's type lock: "once declared, the type of a port shall not change".
  if (as && as->strongly_typed && (!e.type || !e.type->strongly_typed)) e.type = as;
  write(e, std::move(v), stamp);
}

namespace {
/// The type a dynamically typed value declares: its kind, or none for objects and nothing.
TypeRef typeOfKind(const Value& v) {
  switch (v.kind()) {
    case Value::Kind::Bool: return typeOf<bool>();
    case Value::Kind::Integer: return typeOf<long>();
    case Value::Kind::Real: return typeOf<double>();
    case Value::Kind::String: return typeOf<std::string>();
    default: return nullptr;
  }
}
}  // namespace

void Blackboard::set(std::string_view key, Value v, Time stamp) {
  const TypeRef as = typeOfKind(v);
  Entry* e = getEntry(key);
  if (!e) e = &createEntry(key, as ? as : anyType());
  try {
    write(*e, std::move(v), stamp);  // a dynamic value locks nothing, as BT.CPP's set<Any>
  } catch (const ConversionError& ex) {
    throw ConversionError(fmt::format("Blackboard::set({}): the entry has type [{}]: {}", key, e->type->name, ex.what()));
  }
}

void Blackboard::setTyped(std::string_view key, Value v, const TypeRef& as, bool untyped_when_new) {
  if (!as) {
    set(key, std::move(v));
    return;
  }
  Entry* e = getEntry(key);
  if (!e) e = &createEntry(key, untyped_when_new ? anyType() : as);
  else if (!e->type || !e->type->strongly_typed) e->type = as;
  try {
    write(*e, std::move(v), {});
  } catch (const ConversionError& ex) {
    throw ConversionError(fmt::format("Blackboard::set({}): once declared, the type of an entry shall not change: it has type [{}], written [{}]: {}", key,
                                      e->type->name, as->name, ex.what()));
  }
}

void Blackboard::addSubtreeRemapping(std::string internal, std::string external) {
  internal_to_external_[std::move(internal)] = std::move(external);
}

std::vector<std::string> Blackboard::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, e] : storage_) out.push_back(k);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace brigade::bt
