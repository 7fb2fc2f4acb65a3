// libFuzzer target: the OctoMap .bt reader must reject any byte string with brigade::Error, never
// crash or recurse without bound.
#include <cstdint>
#include <string>
#include <string_view>

#include "brigade/core/error.hpp"
#include "brigade/io/octomap_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Most inputs would fail at the magic line; give the fuzzer a valid header half of the time so
  // it spends its effort on the tree data.
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (size > 0 && (data[0] & 1)) {
    bytes = "# Octomap OcTree binary file\nid OcTree\nsize " + std::to_string(size % 64) +
            "\nres 0.1\ndata\n" + bytes.substr(1);
  }
  try {
    (void)brigade::io::parseOctomap(bytes, "fuzz.bt");
  } catch (const brigade::Error&) {
  }
  return 0;
}
