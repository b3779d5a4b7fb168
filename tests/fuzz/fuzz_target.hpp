// One fuzz target: feeds arbitrary bytes to a reader. Input errors are the expected answer to
// bad bytes; anything else (a crash, another exception) is a finding. Built either with
// libFuzzer (clang, scripts/fuzz) or with fuzz_driver.cpp (any compiler, the default tests).
#pragma once

#include "core/error.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

// Runs `read` on the input; returns 0 whether it parsed or refused with InputError/RunError.
template <class Read> int fuzz_guarded(Read&& read) {
  try {
    read();
  } catch (const pstac::InputError&) {
  } catch (const pstac::RunError&) {
  }
  return 0;
}

inline std::string fuzz_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
