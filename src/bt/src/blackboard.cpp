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
  if (parent_) {
    if (auto it = internal_to_external_.find(key); it != internal_to_external_.end()) return parent_->createEntry(it->second, std::move(type));
    if (autoremap_ && !isPrivateKey(key)) return parent_->createEntry(key, std::move(type));
  }
  if (auto it = storage_.find(key); it != storage_.end()) {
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

void Blackboard::set(std::string_view key, Value v, Time stamp) {
  Entry* e = getEntry(key);
  if (!e) {
    TypeRef t = anyType();
    switch (v.kind()) {
      case Value::Kind::Bool: t = typeOf<bool>(); break;
      case Value::Kind::Integer: t = typeOf<long>(); break;
      case Value::Kind::Real: t = typeOf<double>(); break;
      case Value::Kind::String: t = typeOf<std::string>(); break;
      default: break;
    }
    e = &createEntry(key, t);
  }
  write(*e, std::move(v), stamp);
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
