// libFuzzer target: scene file bytes -> parse_scene, the parser behind `meniscus run` and
// `meniscus validate`. It may accept or reject; it may not crash, hang, leak, throw anything
// but InputError, or reject with error lines that break fuzz/error_lines.hpp.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz/error_lines.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/scene_parse.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // The resolution check compares against free memory; a fixed figure keeps runs reproducible.
  setenv("MENISCUS_MEMORY_LIMIT", "8G", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    meniscus::pipeline::parse_scene(text, "scenes/fuzz_input.json", "scenes");  // a typical name
  } catch (const meniscus::pipeline::InputError& e) {
    meniscus::fuzz::check_error_lines(e.messages());
  }
  return 0;
}
