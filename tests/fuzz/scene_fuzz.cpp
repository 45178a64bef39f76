// Arbitrary bytes as a scene file: the parser must never crash, hang or leak; InputError is fine.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hapticd::scene::ParseOptions options;
  options.load_files = false;  // no file system access from fuzz inputs
  try {
    const auto spec = hapticd::scene::parse_scene(text, "fuzz.yaml", "", options);
    (void)hapticd::scene::summarize(spec);
  } catch (const hapticd::InputError&) {
  }
  return 0;
}
