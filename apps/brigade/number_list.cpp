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

}  // namespace brigade::app
