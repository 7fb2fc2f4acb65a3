#include "brigade/bt/file_logger.hpp"

#include <array>
#include <cstring>
#include <sstream>

#include <fmt/format.h>

namespace brigade::bt {

namespace {
constexpr std::string_view kMagic = "BTCPP4-FileLogger2";
constexpr std::uint8_t kProtocol = 1;

template <class T>
void putLittleEndian(std::string& out, T v, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xffu));
}

std::uint64_t getLittleEndian(const std::string& s, std::size_t at, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}
}  // namespace

FileLogger::FileLogger(Tree& tree, const std::filesystem::path& path) : tree_(tree), path_(path) {
  if (path.extension() != ".btlog") failFile(path, "the file extension must be .btlog (Groot2 opens only those)");
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) failFile(path, "cannot open for writing");
  const std::string xml = tree.toXml(true, true);
  std::string head(kMagic);
  head.push_back(static_cast<char>(kProtocol));
  putLittleEndian(head, static_cast<std::uint32_t>(xml.size()), 4);
  head += xml;
  start_ = tree.context().now();
  putLittleEndian(head, static_cast<std::uint64_t>(start_.nanoseconds / 1000), 8);
  out_.write(head.data(), static_cast<std::streamsize>(head.size()));
  tree_.addObserver(this);
}

FileLogger::~FileLogger() {
  tree_.removeObserver(this);
  out_.flush();
}

void FileLogger::onStatusChange(Time when, const TreeNode& node, NodeStatus, NodeStatus status) {
  std::string rec;
  rec.reserve(9);
  const std::int64_t offset = (when.nanoseconds - start_.nanoseconds) / 1000;
  putLittleEndian(rec, static_cast<std::uint64_t>(offset < 0 ? 0 : offset), 6);
  putLittleEndian(rec, node.uid(), 2);
  rec.push_back(static_cast<char>(status));
  out_.write(rec.data(), 9);
  ++count_;
}

void FileLogger::flush() {
  out_.flush();
  if (!out_) failFile(path_, "write failed");
}

BtLog readBtLog(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) failFile(path, "cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  if (s.size() < kMagic.size() + 1 || s.compare(0, kMagic.size(), kMagic) != 0) failFile(path, "not a BT.CPP FileLogger2 log (the header is not 'BTCPP4-FileLogger2')");
  std::size_t at = kMagic.size();
  if (static_cast<std::uint8_t>(s[at]) != kProtocol) failFile(path, "protocol {} of FileLogger2 is not supported (1 is)", static_cast<int>(static_cast<std::uint8_t>(s[at])));
  ++at;
  if (s.size() < at + 4) failFile(path, "truncated before the XML length");
  const std::size_t xml_size = getLittleEndian(s, at, 4);
  at += 4;
  if (s.size() < at + xml_size + 8) failFile(path, "truncated: the XML is {} bytes and the start time 8, but only {} bytes follow", xml_size, s.size() - at);
  BtLog log;
  log.tree_xml = s.substr(at, xml_size);
  at += xml_size;
  log.start_us = static_cast<std::int64_t>(getLittleEndian(s, at, 8));
  at += 8;
  if ((s.size() - at) % 9 != 0) failFile(path, "truncated transition record at byte {} ({} bytes left, records are 9)", at + (s.size() - at) / 9 * 9, (s.size() - at) % 9);
  for (; at < s.size(); at += 9) {
    BtLog::Transition t;
    t.offset_us = static_cast<std::int64_t>(getLittleEndian(s, at, 6));
    t.uid = static_cast<std::uint16_t>(getLittleEndian(s, at + 6, 2));
    const auto st = static_cast<std::uint8_t>(s[at + 8]);
    if (st > 4) failFile(path, "byte {}: status {} is not a NodeStatus", at + 8, static_cast<int>(st));
    t.status = static_cast<NodeStatus>(st);
    log.transitions.push_back(t);
  }
  return log;
}

}  // namespace brigade::bt
