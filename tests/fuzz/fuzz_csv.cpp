// Fuzz target: the CSV readers: numeric tables with a header, measured data, sieve tables.
#include "dem/size_distribution.hpp"
#include "fuzz_target.hpp"
#include "io/csv_read.hpp"
#include "io/measured_data.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz_text(data, size);
  fuzz_guarded([&] { pstac::io::parse_numeric_text(text, "fuzz.csv", {.header = true}); });
  fuzz_guarded([&] { pstac::io::parse_measured_data(text, "fuzz.csv"); });
  fuzz_guarded([&] { pstac::dem::SizeDistribution::sieve_text(text, "fuzz.csv"); });
  return 0;
}
