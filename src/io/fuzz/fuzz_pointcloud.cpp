// libFuzzer target: the PCD and PLY parsers must reject any byte string with brigade::Error, never
// crash, hang or read out of bounds.
#include <cstdint>
#include <string_view>

#include "brigade/core/error.hpp"
#include "brigade/io/pointcloud_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (auto policy : {brigade::io::NonFinitePoints::Reject, brigade::io::NonFinitePoints::Drop}) {
    try {
      (void)brigade::io::parsePcd(bytes, "fuzz.pcd", {.non_finite = policy});
    } catch (const brigade::Error&) {
    }
    try {
      (void)brigade::io::parsePly(bytes, "fuzz.ply", {.non_finite = policy});
    } catch (const brigade::Error&) {
    }
  }
  return 0;
}
