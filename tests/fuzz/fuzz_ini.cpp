// Fuzz target: the INI reader (syntax, sections, keys, line tracking).
#include "core/config/raw.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_guarded([&] { pstac::config::parse_ini_text(fuzz_text(data, size), "fuzz.ini"); });
}
