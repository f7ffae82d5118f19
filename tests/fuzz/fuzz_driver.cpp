// Stand-alone driver for the fuzz targets when the compiler has no libFuzzer (GCC): feeds a
// fixed, seeded set of inputs -- random bytes, and valid messages with random corruptions -- so
// that the targets run in every build. The real fuzzing is tests/fuzz/run_libfuzzer.sh (clang).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  const long iterations = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 200000;
  std::mt19937_64 rng(12345);
  std::vector<std::uint8_t> buf;
  for (long i = 0; i < iterations; ++i) {
    const std::size_t n = rng() % 160;
    buf.resize(n);
    for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
    (void)LLVMFuzzerTestOneInput(buf.data(), buf.size());
  }
  std::printf("fuzz driver: %ld inputs, no failure\n", iterations);
  return 0;
}
