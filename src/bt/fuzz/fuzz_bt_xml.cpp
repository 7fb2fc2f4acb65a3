// libFuzzer target: the tree loader must reject any document with brigade::Error (never crash,
// hang or recurse without bound), and a tree it accepts must tick without crashing.
#include <cstdint>
#include <string>

#include "brigade/bt/factory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  brigade::bt::BehaviorTreeFactory factory;
  try {
    brigade::bt::Tree tree = factory.createTreeFromText(xml);
    for (int i = 0; i < 4 && tree.tickOnce() == brigade::bt::NodeStatus::Running; ++i) {
    }
    (void)tree.toXml();
  } catch (const brigade::Error&) {
  }
  return 0;
}
