// A small mutation fuzzer for builds without libFuzzer (GCC, the default test run): starts
// from the seed files given, applies random byte mutations (bit flips, interesting bytes,
// insertions, deletions, duplicated and spliced ranges, truncation) and calls the target.
// Deterministic for a given --seed. A crash or a non-input exception ends it non-zero.
//   fuzz_NAME --runs N --seed S SEED_FILE...
#include "fuzz_target.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <vector>

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes read_file(const char* path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "fuzz: cannot read seed %s\n", path);
    std::exit(2);
  }
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

void mutate(Bytes& b, const std::vector<Bytes>& seeds, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  static const std::uint8_t interesting[] = {0,   1,   0x7f, 0x80, 0xff, '\n', '[', ']',  '=',
                                             ',', '#', '-',  '.',  'e',  '9',  ' ', '\0', ';'};
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int k = 0; k < edits; ++k) {
    switch (rng() % 7) {
    case 0:
      if (!b.empty()) b[pick(b.size())] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      break;
    case 1:
      if (!b.empty()) b[pick(b.size())] = interesting[pick(sizeof interesting)];
      break;
    case 2: {
      const std::size_t at = pick(b.size() + 1), n = 1 + pick(8);
      for (std::size_t i = 0; i < n; ++i)
        b.insert(b.begin() + static_cast<long>(at), static_cast<std::uint8_t>(rng()));
      break;
    }
    case 3:
      if (!b.empty()) {
        const std::size_t at = pick(b.size()),
                          n = 1 + pick(std::min<std::size_t>(64, b.size() - at));
        b.erase(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
      }
      break;
    case 4:
      if (!b.empty() && b.size() < (1u << 20)) {
        const std::size_t at = pick(b.size()),
                          n = 1 + pick(std::min<std::size_t>(256, b.size() - at));
        const Bytes chunk(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
        b.insert(b.begin() + static_cast<long>(pick(b.size() + 1)), chunk.begin(), chunk.end());
      }
      break;
    case 5:
      if (!b.empty()) b.resize(pick(b.size()));
      break;
    default: {
      const Bytes& other = seeds[pick(seeds.size())];
      if (!other.empty()) {
        const std::size_t from = pick(other.size()),
                          n = 1 + pick(std::min<std::size_t>(256, other.size() - from));
        const std::size_t at = pick(b.size() + 1);
        b.insert(b.begin() + static_cast<long>(at), other.begin() + static_cast<long>(from),
                 other.begin() + static_cast<long>(from + n));
      }
    }
    }
  }
}

} // namespace

int main(int argc, char** argv) {
  long runs = 1000;
  std::uint64_t seed = 1;
  std::vector<Bytes> seeds;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = std::strtoull(argv[++i], nullptr, 10);
    else
      seeds.push_back(read_file(argv[i]));
  }
  if (seeds.empty()) seeds.emplace_back();
  std::mt19937_64 rng(seed);
  long run = 0;
  try {
    for (const Bytes& s : seeds) LLVMFuzzerTestOneInput(s.data(), s.size()), ++run;
    for (; run < runs; ++run) {
      Bytes b = seeds[static_cast<std::size_t>(rng() % seeds.size())];
      mutate(b, seeds, rng);
      LLVMFuzzerTestOneInput(b.data(), b.size());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: run %ld (seed %llu): %s\n", run,
                 static_cast<unsigned long long>(seed), e.what());
    return 1;
  }
  std::printf("fuzz: %ld executions, no crash, no unexpected exception (seed %llu)\n", run,
              static_cast<unsigned long long>(seed));
  return 0;
}
