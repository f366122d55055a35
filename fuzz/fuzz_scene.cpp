// libFuzzer target: the scene JSON parser and the planner. Any input must either parse or end
// in a pattern::Error; anything else escaping (a json type_error, a crash, a sanitizer report)
// is a finding. Paths resolve against meshes/scenes/ so that the docs' examples find their meshes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "pattern/error.h"
#include "pattern/io/scene.h"
#include "pattern/pipeline/pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false, /*ignore_comments=*/true);
  if (j.is_discarded()) return 0;
  try {
    const pattern::Scene scene = pattern::parse_scene(j, PATTERN_FUZZ_SCENE_DIR);
    pattern::plan_run(pattern::builtin_registry(), scene, {});
  } catch (const pattern::Error& e) {
    // A refusal must say something.
    if (e.message().empty()) __builtin_trap();
  }
  return 0;
}
