// libFuzzer target for the settings JSON reader: apply, then validate.
#include <string>

#include "curvy/settings/schema.hpp"
#include "curvy/settings/settings.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    curvy::Settings s;
    curvy::apply_json_text(s, text, "fuzz.json");
    curvy::validate_settings(s);
  } catch (const curvy::Error&) {
  }
  return 0;
}
