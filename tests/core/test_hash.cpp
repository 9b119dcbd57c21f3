// The checksum of the grid and tail-cache files (core/detail/hash.hpp): its digest depends on
// the bytes alone, not on how they are split into update() calls, and it changes with any
// flipped bit, a truncation or a zero appended.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "core/detail/hash.hpp"

namespace dmg {
namespace {

std::uint64_t oneShot(const std::vector<unsigned char>& bytes, std::size_t n) {
  detail::Hasher64 h;
  h.update(bytes.data(), n);
  return h.digest();
}

TEST(Hasher64, TheDigestDoesNotDependOnTheSplit) {
  std::mt19937_64 rng(7);
  std::vector<unsigned char> bytes(5000);
  for (auto& b : bytes) b = static_cast<unsigned char>(rng());
  for (const std::size_t n : {0u, 1u, 7u, 8u, 31u, 32u, 33u, 100u, 4099u, 5000u}) {
    const std::uint64_t whole = oneShot(bytes, n);
    for (int trial = 0; trial < 200; ++trial) {
      detail::Hasher64 h;
      for (std::size_t at = 0; at < n;) {  // pieces of 0..80 bytes: every fast-path phase
        const std::size_t piece = std::min<std::size_t>(n - at, rng() % 81);
        h.update(bytes.data() + at, piece);
        at += piece;
      }
      ASSERT_EQ(h.digest(), whole) << n << " bytes, trial " << trial;
    }
  }
}

TEST(Hasher64, AnyChangeChangesTheDigest) {
  std::vector<unsigned char> bytes(1000, 0);
  const std::uint64_t base = oneShot(bytes, bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      bytes[i] ^= static_cast<unsigned char>(1u << bit);
      EXPECT_NE(oneShot(bytes, bytes.size()), base) << "byte " << i << " bit " << bit;
      bytes[i] ^= static_cast<unsigned char>(1u << bit);
    }
  EXPECT_NE(oneShot(bytes, 999), base);  // truncated
  bytes.push_back(0);
  EXPECT_NE(oneShot(bytes, bytes.size()), base);  // a zero appended
}

}  // namespace
}  // namespace dmg
