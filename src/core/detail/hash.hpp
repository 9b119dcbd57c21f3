// A fast 64-bit checksum of byte ranges (private header): four independent lanes of 64-bit
// multiply–xorshift mixing over 8-byte words, so a gigabyte of grid hashes in well under a
// second. It detects corruption and truncation; it is not a cryptographic hash.
// The digest depends only on the bytes, not on how they are split into update() calls: the
// k-th 8-byte word of the stream always goes to lane k mod 4, through the 32-byte fast path or
// the word buffer alike (a reader may hash a section in blocks that the writer hashed whole).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace dmg::detail {

class Hasher64 {
 public:
  void update(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    total_ += bytes;
    while (bytes > 0 && pending_ > 0) {  // finish a partial word
      buffer_[pending_++] = *p++;
      --bytes;
      if (pending_ == 8) flushBuffer();
    }
    while (pending_ == 0 && bytes >= 32) {  // four words from lane next_ on: next_ is unchanged
      std::uint64_t w[4];
      std::memcpy(w, p, 32);
      for (int i = 0; i < 4; ++i) {
        std::uint64_t& lane = lanes_[(next_ + i) % 4];
        lane = mix(lane ^ w[i]);
      }
      p += 32;
      bytes -= 32;
    }
    while (bytes > 0) {
      buffer_[pending_++] = *p++;
      --bytes;
      if (pending_ == 8) flushBuffer();
    }
  }

  template <class T>
  void value(const T& v) {
    update(&v, sizeof v);
  }

  std::uint64_t digest() const {
    std::uint64_t tail = 0;
    std::memcpy(&tail, buffer_, pending_);
    std::uint64_t h = mix(lanes_[0] ^ tail ^ (static_cast<std::uint64_t>(pending_) << 56));
    for (int i = 1; i < 4; ++i) h = mix(h ^ lanes_[i]);
    return mix(h ^ total_);
  }

 private:
  static std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  void flushBuffer() {
    std::uint64_t w;
    std::memcpy(&w, buffer_, 8);
    lanes_[next_] = mix(lanes_[next_] ^ w);
    next_ = (next_ + 1) % 4;
    pending_ = 0;
  }

  std::uint64_t lanes_[4] = {1, 2, 3, 4};
  unsigned char buffer_[8] = {};
  std::size_t pending_ = 0;
  int next_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace dmg::detail
