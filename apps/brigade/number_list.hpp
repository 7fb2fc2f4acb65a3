#pragma once
// Comma-separated numbers on the command line ("x,y,z,yaw"), one parser for every subcommand.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace brigade::app {

/// The finite numbers in `text`, or brigade::Error naming `option` and the bad field. With
/// `count` > 0 the list must have exactly that many, described by `layout` in the message.
std::vector<double> parseNumberList(const std::string& text, const std::string& option, std::size_t count = 0,
                                    const std::string& layout = "");

/// A seed range "A..B" (inclusive, A <= B) or one seed "A", or brigade::Error naming `option`.
std::pair<std::uint64_t, std::uint64_t> parseSeedRange(const std::string& text, const std::string& option);

}  // namespace brigade::app
