#include <sys/mman.h>

#include <cstdlib>
#include <new>

#include "dmg/transform/fourier.hpp"

namespace dmg::detail {

void* allocateLarge(std::size_t bytes) {
  constexpr std::size_t kHugePage = std::size_t(2) << 20;
  if (bytes < kHugePage) {
    void* p = std::malloc(bytes ? bytes : 1);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (!p) throw std::bad_alloc();
  // Advice only: where transparent huge pages are off, this fails harmlessly.
  madvise(p, rounded, MADV_HUGEPAGE);
  return p;
}

void freeLarge(void* p) noexcept { std::free(p); }

}  // namespace dmg::detail
