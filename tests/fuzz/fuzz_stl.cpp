// Fuzz target: the STL readers, ASCII and binary (the format is detected from the bytes).
#include "fuzz_target.hpp"
#include "mesh/stl_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_guarded([&] {
    pstac::mesh::parse_stl(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.stl");
  });
}
