// libFuzzer target: the script parser and evaluator must reject any text with brigade::Error.
#include <cstdint>
#include <string>

#include "brigade/bt/script.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string code(reinterpret_cast<const char*>(data), size);
  auto bb = brigade::bt::Blackboard::create();
  bb->set("x", brigade::bt::Value(1.5));
  bb->set("s", brigade::bt::Value("text"));
  const brigade::bt::ScriptEnums enums{{"RED", 1}};
  try {
    const auto script = brigade::bt::Script::parse(code);
    brigade::bt::ScriptContext ctx{bb.get(), &enums, {}};
    (void)script.evaluate(ctx);
  } catch (const brigade::Error&) {
  }
  return 0;
}
