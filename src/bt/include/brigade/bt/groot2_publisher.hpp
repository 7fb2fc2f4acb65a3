#pragma once
// Serves a running tree to Groot2 over ZeroMQ with BT.CPP's Groot2 protocol (version 2): a REP
// socket on `port` (default 1667) answers FULLTREE (the tree XML with _uid), STATUS (uid and
// status of every node), BLACKBOARD (msgpack of the named subtrees' blackboards), and recording
// (TOGGLE_RECORDING, GET_TRANSITIONS); a PUB socket is bound on port + 1 as BT.CPP does.
// Breakpoints and hooks (Groot2 PRO) are answered with an error.
//
// The server runs on its own thread and never touches the tree: statuses come through the
// observer, and blackboards from snapshots the ticking thread takes with snapshotBlackboards()
// (the executive calls it after each tick), so serving Groot2 races with nothing.

#include <memory>
#include <string>

#include "brigade/bt/tree.hpp"

namespace brigade::bt {

class Groot2Publisher final : public StatusObserver {
 public:
  /// Binds tcp://*:port and port + 1; throws Error when a port is taken.
  explicit Groot2Publisher(Tree& tree, unsigned port = 1667);
  ~Groot2Publisher() override;
  Groot2Publisher(const Groot2Publisher&) = delete;
  Groot2Publisher& operator=(const Groot2Publisher&) = delete;

  void onStatusChange(Time when, const TreeNode& node, NodeStatus previous, NodeStatus status) override;
  /// Copies the subtrees' blackboards for BLACKBOARD requests (call from the ticking thread).
  void snapshotBlackboards();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Tree& tree_;
};

}  // namespace brigade::bt
