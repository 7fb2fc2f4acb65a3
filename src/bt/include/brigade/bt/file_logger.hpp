#pragma once
// Logs a tree's status changes in BehaviorTree.CPP's FileLogger2 format, which Groot2 replays:
//   "BTCPP4-FileLogger2", protocol byte 1, int32 length of the tree XML (with every node's
//   _uid, as BT.CPP's WriteTreeToXML writes it), the XML, int64 start time [us], then one 9-byte
//   record per transition: 6 bytes of microseconds since the start, uint16 uid, uint8 status.
// Times are the tree's clock (simulated time in a trial). Writes go through a buffer on the
// ticking thread: no writer thread, so a trial's log is the same on every run.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "brigade/bt/tree.hpp"

namespace brigade::bt {

class FileLogger final : public StatusObserver {
 public:
  /// Starts the log; the file must end in .btlog. Throws FileError. The tree must outlive the
  /// logger.
  FileLogger(Tree& tree, const std::filesystem::path& path);
  ~FileLogger() override;
  FileLogger(const FileLogger&) = delete;
  FileLogger& operator=(const FileLogger&) = delete;

  void onStatusChange(Time when, const TreeNode& node, NodeStatus previous, NodeStatus status) override;
  void flush();
  std::size_t transitions() const { return count_; }

 private:
  Tree& tree_;
  std::filesystem::path path_;
  std::ofstream out_;
  Time start_;
  std::size_t count_ = 0;
};

/// A .btlog read back.
struct BtLog {
  struct Transition {
    std::int64_t offset_us = 0;  ///< since `start_us`
    std::uint16_t uid = 0;
    NodeStatus status = NodeStatus::Idle;
  };
  std::string tree_xml;
  std::int64_t start_us = 0;
  std::vector<Transition> transitions;
};

/// Reads a FileLogger2 file; throws FileError naming what is wrong (bad header, truncated XML or
/// record, unknown status).
BtLog readBtLog(const std::filesystem::path& path);

}  // namespace brigade::bt
