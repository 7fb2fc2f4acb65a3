#pragma once
// Comma-separated numbers on the command line ("x,y,z,yaw"), one parser for every subcommand.

#include <string>
#include <vector>

namespace brigade::app {

/// The finite numbers in `text`, or brigade::Error naming `option` and the bad field. With
/// `count` > 0 the list must have exactly that many, described by `layout` in the message.
std::vector<double> parseNumberList(const std::string& text, const std::string& option, std::size_t count = 0,
                                    const std::string& layout = "");

}  // namespace brigade::app
