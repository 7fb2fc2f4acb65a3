#include "number_list.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "brigade/core/error.hpp"

namespace brigade::app {

std::vector<double> parseNumberList(const std::string& text, const std::string& option, std::size_t count,
                                    const std::string& layout) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string field;
  while (std::getline(in, field, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(field, &used));
      if (used != field.size()) throw std::invalid_argument(field);
    } catch (const std::exception&) {
      throw Error(fmt::format("{}: '{}' is not a number", option, field));
    }
    if (!std::isfinite(v.back())) throw Error(fmt::format("{}: '{}' is not finite", option, field));
  }
  if (count > 0 && v.size() != count)
    throw Error(fmt::format("{}: expected {} ({} comma-separated numbers), got '{}'", option, layout, count, text));
  return v;
}

std::pair<std::uint64_t, std::uint64_t> parseSeedRange(const std::string& text, const std::string& option) {
  const auto dots = text.find("..");
  auto number = [&](const std::string& s) -> std::uint64_t {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
      throw Error(fmt::format("{}: '{}' is not a seed range A..B of non-negative integers", option, text));
    return std::stoull(s);
  };
  const std::uint64_t a = number(text.substr(0, dots));
  const std::uint64_t b = dots == std::string::npos ? a : number(text.substr(dots + 2));
  if (b < a) throw Error(fmt::format("{}: '{}' ends before it starts", option, text));
  if (b - a >= 10000) throw Error(fmt::format("{}: '{}' has more than 10000 seeds", option, text));
  return {a, b};
}

}  // namespace brigade::app
