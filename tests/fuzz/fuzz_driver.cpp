// Stand-alone driver for the fuzz targets when the compiler has no libFuzzer (GCC, the asan
// preset): a seeded, bounded loop with the same structure-aware mutators as the libFuzzer runs.
// A target that defines LLVMFuzzerCustomMutator is driven by it from an empty input (each mutator
// builds valid messages from nothing, then mutates their fields); each input is run, and a pool
// of the last inputs is mutated further, so sequences grow and change as under libFuzzer (without
// its coverage feedback); a target without a mutator gets byte mutations of the pool and fresh
// random inputs. Files named on the command line are seeds (e.g. the scenario files), and
// replayed first: that is how a crash reproducer is kept as a regression test.
//   fuzz_smoke_X ITERATIONS [SEED_FILE|SEED_DIR ...]
// The coverage-guided fuzzing is run_libfuzzer.sh (clang); see docs/fuzzing.md.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) __attribute__((weak));
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) __attribute__((weak));

namespace {

std::mt19937_64 g_rng(12345);
constexpr std::size_t kMaxSize = 16384;

std::vector<std::uint8_t> read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void add_seeds(const char* arg, std::vector<std::vector<std::uint8_t>>* seeds) {
  const std::filesystem::path p(arg);
  if (std::filesystem::is_directory(p)) {
    for (const auto& e : std::filesystem::directory_iterator(p)) {
      if (e.is_regular_file()) seeds->push_back(read_file(e.path()));
    }
  } else if (std::filesystem::is_regular_file(p)) {
    seeds->push_back(read_file(p));
  } else {
    std::fprintf(stderr, "fuzz driver: no seed file %s\n", arg);
    std::exit(2);
  }
}

}  // namespace

// The byte-level mutations libFuzzer would make: flip, set, insert, erase, truncate.
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size) {
  const unsigned n = 1 + static_cast<unsigned>(g_rng() % 4);
  for (unsigned k = 0; k < n; ++k) {
    const std::uint64_t r = g_rng();
    switch (r % 5) {
      case 0:
        if (size > 0) data[(r >> 8) % size] ^= static_cast<std::uint8_t>(1u << ((r >> 4) % 8));
        break;
      case 1:
        if (size > 0) data[(r >> 8) % size] = static_cast<std::uint8_t>(r >> 32);
        break;
      case 2:
        if (size < max_size) {
          const std::size_t at = (r >> 8) % (size + 1);
          for (std::size_t i = size; i > at; --i) data[i] = data[i - 1];
          data[at] = static_cast<std::uint8_t>(r >> 40);
          ++size;
        }
        break;
      case 3:
        if (size > 0) {
          const std::size_t at = (r >> 8) % size;
          for (std::size_t i = at; i + 1 < size; ++i) data[i] = data[i + 1];
          --size;
        }
        break;
      default:
        if (size > 0) size = (r >> 8) % size;
        break;
    }
  }
  return size;
}

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize != nullptr) (void)LLVMFuzzerInitialize(&argc, &argv);
  const long iterations = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 200000;
  std::vector<std::vector<std::uint8_t>> pool;
  for (int i = 2; i < argc; ++i) add_seeds(argv[i], &pool);
  for (const auto& s : pool) (void)LLVMFuzzerTestOneInput(s.data(), s.size());
  const std::size_t seeds = pool.size();
  if (pool.empty()) pool.emplace_back();
  constexpr std::size_t kPool = 64;
  std::vector<std::uint8_t> buf(kMaxSize);
  for (long i = 0; i < iterations; ++i) {
    const auto& parent = pool[g_rng() % pool.size()];
    const std::size_t n0 = parent.size() < kMaxSize ? parent.size() : kMaxSize;
    std::copy(parent.begin(), parent.begin() + static_cast<std::ptrdiff_t>(n0), buf.begin());
    std::size_t n = 0;
    if (LLVMFuzzerCustomMutator != nullptr) {
      n = LLVMFuzzerCustomMutator(buf.data(), n0, kMaxSize, static_cast<unsigned>(g_rng()));
    } else if (g_rng() % 2 == 0) {
      n = LLVMFuzzerMutate(buf.data(), n0, kMaxSize);
    } else {  // a target without a mutator: also fresh random inputs of any size up to 512 bytes
      n = g_rng() % 513;
      for (std::size_t k = 0; k < n; ++k) buf[k] = static_cast<std::uint8_t>(g_rng());
    }
    (void)LLVMFuzzerTestOneInput(buf.data(), n);
    std::vector<std::uint8_t> child(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    if (pool.size() < kPool) {
      pool.push_back(std::move(child));
    } else {
      const std::size_t keep = seeds < pool.size() ? seeds : pool.size() - 1;  // seeds stay
      pool[keep + g_rng() % (pool.size() - keep)] = std::move(child);
    }
  }
  std::printf("fuzz driver: %zu seeds, %ld mutated inputs, no failure\n", seeds, iterations);
  return 0;
}
