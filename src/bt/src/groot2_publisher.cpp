#include "brigade/bt/groot2_publisher.hpp"

#include <atomic>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <zmq.hpp>
#include <zmq_addon.hpp>

namespace brigade::bt {

namespace {

constexpr std::uint8_t kProtocol = 2;
constexpr std::size_t kRequestHeaderSize = 6;  // protocol, type, uint32 id

nlohmann::json toJson(const Value& v) {
  switch (v.kind()) {
    case Value::Kind::Bool: return v.asBool();
    case Value::Kind::Integer: return v.asInteger();
    case Value::Kind::Real: return v.asRealUnchecked();
    case Value::Kind::String: return v.asString();
    case Value::Kind::Other:
      if (const auto* p = std::any_cast<Eigen::Vector3d>(&v.asObject())) return nlohmann::json{{"x", p->x()}, {"y", p->y()}, {"z", p->z()}};
      return v.toText();
    case Value::Kind::Empty: break;
  }
  return nullptr;
}

}  // namespace

struct Groot2Publisher::Impl {
  zmq::context_t context{1};
  zmq::socket_t server{context, zmq::socket_type::rep};
  zmq::socket_t publisher{context, zmq::socket_type::pub};
  std::thread thread;
  std::atomic<bool> running{true};

  std::mutex mutex;  // guards everything below
  std::string tree_xml;
  std::array<char, 16> tree_id{};
  std::string status;                        // uid (2 bytes) + status (1) per node
  std::map<std::uint16_t, std::size_t> at;   // uid -> offset of its status byte
  std::map<std::string, nlohmann::json> blackboards;  // subtree name -> exported entries
  bool recording = false;
  std::int64_t recording_start_us = 0;
  std::deque<std::array<char, 9>> transitions;

  void serve();
  std::string reply(const std::string& header, const zmq::multipart_t& request, std::string& error);
};

Groot2Publisher::Groot2Publisher(Tree& tree, unsigned port) : impl_(std::make_unique<Impl>()), tree_(tree) {
  impl_->tree_xml = tree.toXml(true, true);
  // A tree id derived from its XML: Groot2 sees the same id for the same tree, run after run.
  const std::size_t h1 = std::hash<std::string>{}(impl_->tree_xml), h2 = std::hash<std::string>{}(impl_->tree_xml + "#");
  std::memcpy(impl_->tree_id.data(), &h1, 8);
  std::memcpy(impl_->tree_id.data() + 8, &h2, 8);
  for (const auto& n : tree.nodes()) {
    const std::uint16_t uid = n->uid();
    impl_->status.append(reinterpret_cast<const char*>(&uid), 2);
    impl_->at[uid] = impl_->status.size();
    impl_->status.push_back(static_cast<char>(n->status()));
  }
  try {
    impl_->server.set(zmq::sockopt::linger, 0);
    impl_->server.set(zmq::sockopt::rcvtimeo, 100);
    impl_->publisher.set(zmq::sockopt::linger, 0);
    impl_->server.bind(fmt::format("tcp://*:{}", port));
    impl_->publisher.bind(fmt::format("tcp://*:{}", port + 1));
  } catch (const zmq::error_t& e) {
    throw Error(fmt::format("Groot2 publisher: cannot bind ports {} and {}: {}", port, port + 1, e.what()));
  }
  tree_.addObserver(this);
  impl_->thread = std::thread([this] { impl_->serve(); });
}

Groot2Publisher::~Groot2Publisher() {
  tree_.removeObserver(this);
  impl_->running = false;
  if (impl_->thread.joinable()) impl_->thread.join();
}

void Groot2Publisher::onStatusChange(Time when, const TreeNode& node, NodeStatus, NodeStatus status) {
  const std::lock_guard lock(impl_->mutex);
  if (auto it = impl_->at.find(node.uid()); it != impl_->at.end()) impl_->status[it->second] = static_cast<char>(status);
  if (impl_->recording) {
    std::array<char, 9> rec{};
    const std::int64_t us = when.nanoseconds / 1000 - impl_->recording_start_us;
    const std::uint64_t offset = us < 0 ? 0 : static_cast<std::uint64_t>(us);
    const std::uint16_t uid = node.uid();
    std::memcpy(rec.data(), &offset, 6);
    std::memcpy(rec.data() + 6, &uid, 2);
    rec[8] = static_cast<char>(status);
    impl_->transitions.push_back(rec);
    if (impl_->transitions.size() > 100000) impl_->transitions.pop_front();
  }
}

void Groot2Publisher::snapshotBlackboards() {
  std::map<std::string, nlohmann::json> snap;
  for (const auto& s : tree_.subtrees()) {
    nlohmann::json entries = nlohmann::json::object();
    for (const auto& key : s.blackboard->keys()) {
      const auto* e = s.blackboard->getEntry(key);
      if (e && !e->value.empty()) entries[key] = toJson(e->value);
    }
    snap[s.instance_name.empty() ? s.tree_id : s.instance_name] = std::move(entries);
  }
  const std::lock_guard lock(impl_->mutex);
  impl_->blackboards = std::move(snap);
}

std::string Groot2Publisher::Impl::reply(const std::string& header, const zmq::multipart_t& request, std::string& error) {
  const char type = header[1];
  const std::lock_guard lock(mutex);
  switch (type) {
    case 'T': return tree_xml;
    case 'S': return status;
    case 'B': {
      if (request.size() != 2) return error = "must be 2 parts message", "";
      const std::string names = request[1].to_string();
      nlohmann::json out = nlohmann::json::object();
      std::size_t start = 0;
      while (start <= names.size()) {
        const std::size_t end = std::min(names.find(';', start), names.size());
        const std::string name = names.substr(start, end - start);
        if (auto it = blackboards.find(name); it != blackboards.end()) out[name] = it->second;
        start = end + 1;
      }
      const auto bytes = nlohmann::json::to_msgpack(out);
      return std::string(bytes.begin(), bytes.end());
    }
    case 'r': {
      if (request.size() != 2) return error = "must be 2 parts message", "";
      const std::string cmd = request[1].to_string();
      if (cmd == "start") {
        recording = true;
        transitions.clear();
        recording_start_us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
        return std::to_string(recording_start_us);
      }
      recording = false;
      return {};
    }
    case 't': {
      std::string out;
      for (const auto& r : transitions) out.append(r.data(), r.size());
      transitions.clear();
      return out;
    }
    default: return error = "this request is not supported (breakpoints and hooks are Groot2 PRO features BT.CPP's publisher has and this one has not)", "";
  }
}

void Groot2Publisher::Impl::serve() {
  while (running) {
    zmq::multipart_t request;
    bool got = false;
    try {
      got = request.recv(server);
    } catch (const zmq::error_t&) {
      break;
    }
    if (!got || request.empty()) continue;
    const std::string header = request[0].to_string();
    zmq::multipart_t out;
    std::string error;
    if (header.size() != kRequestHeaderSize) {
      error = "wrong request header";
    } else {
      std::string body = reply(header, request, error);
      if (error.empty()) {
        std::string h = header;
        h[0] = static_cast<char>(kProtocol);
        h.append(tree_id.data(), tree_id.size());
        out.addstr(h);
        out.addstr(body);
      }
    }
    if (!error.empty()) {
      out.clear();
      out.addstr("error");
      out.addstr(error);
    }
    try {
      out.send(server);
    } catch (const zmq::error_t&) {
      break;
    }
  }
}

}  // namespace brigade::bt
