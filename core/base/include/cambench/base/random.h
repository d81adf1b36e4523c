// Portable random numbers: fixed algorithms (SplitMix64 seeding xoshiro256**) and our own uniform and
// normal transforms, because std::*_distribution output differs between standard libraries.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace cambench {

// SplitMix64: a bijective mixing of a 64-bit counter, used to seed and to derive streams.
std::uint64_t splitmix64(std::uint64_t& state);

// The seed of an independent stream for (master seed, item index, purpose): each part passes through
// SplitMix64's mixing, so neighbouring indices or purposes give unrelated streams, and the stream of
// item k does not depend on how many items there are or which thread draws it.
std::uint64_t derive_seed(std::uint64_t master_seed, std::uint64_t index, std::uint64_t purpose);

// FNV-1a (64 bit) of bytes: a stable fingerprint of files and ids (not cryptographic), and its
// 16-digit lower-case hex form.
std::uint64_t fnv1a64(std::string_view bytes);
std::string hex64(std::uint64_t value);

class Random {
 public:
  explicit Random(std::uint64_t seed);
  std::uint64_t next_u64();
  // Uniform on [0, 1) with 53 random bits.
  double uniform();
  // Standard normal (Box-Muller, both values of a pair used).
  double normal();

 private:
  std::array<std::uint64_t, 4> s_{};
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace cambench
