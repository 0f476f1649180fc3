#include "botlab/common/random.hpp"

#include <stdexcept>

namespace botlab {
namespace {

std::seed_seq stream_seed_sequence(uint64_t seed, std::string_view stream, uint64_t index) {
  if (stream.empty()) throw std::invalid_argument("Rng: a named stream needs a name");
  const uint64_t name = fnv1a64(stream);
  const auto low = [](uint64_t v) { return static_cast<uint32_t>(v); };
  const auto high = [](uint64_t v) { return static_cast<uint32_t>(v >> 32); };
  return std::seed_seq{low(seed), high(seed), low(name), high(name), low(index), high(index)};
}

}  // namespace

uint64_t fnv1a64(std::string_view text) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

Rng::Rng(uint64_t seed) : engine_(seed) {}

Rng::Rng(uint64_t seed, std::string_view stream, uint64_t index) {
  std::seed_seq sequence = stream_seed_sequence(seed, stream, index);
  engine_.seed(sequence);
}

}  // namespace botlab
