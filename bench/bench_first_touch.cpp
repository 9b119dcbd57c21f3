// First touch of a large buffer: what LargeBufferAllocator (include/dmg/transform/fourier.hpp)
// saves. The same size is allocated in 4 KiB pages (madvise MADV_NOHUGEPAGE) and with
// detail::allocateLarge (2 MiB-aligned, MADV_HUGEPAGE), then written once in full, as every
// user of the allocator writes its buffer before reading it; a second write of the same
// buffer is the floor (memory bandwidth, no page faults). The runs alternate, medians.
//   bench_first_touch [--mb 539] [--runs 5] [--quick]
// 539 MB: the spectrum size docs/results.md (transform speed) quotes.
#include <sys/mman.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "dmg/transform/fourier.hpp"

namespace {

using dmg::bench::fmtTime;
using dmg::bench::median;
using dmg::bench::seconds;

constexpr std::size_t kHugePage = std::size_t(2) << 20;

// Seconds of the first full write and of a second one, on a buffer from allocate().
template <class Allocate, class Free>
std::pair<double, double> touch(std::size_t bytes, Allocate allocate, Free release) {
  auto* p = static_cast<unsigned char*>(allocate(bytes));
  const double first = seconds([&] { std::memset(p, 1, bytes); });
  const double second = seconds([&] { std::memset(p, 2, bytes); });
  volatile unsigned char sink = p[bytes / 2];  // the writes are used
  (void)sink;
  release(p);
  return {first, second};
}

void* smallPages(std::size_t bytes) {
  void* p = std::aligned_alloc(kHugePage, (bytes + kHugePage - 1) / kHugePage * kHugePage);
  if (!p) throw std::bad_alloc();
  madvise(p, bytes, MADV_NOHUGEPAGE);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  double mb = 539;
  int runs = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      mb = 64, runs = 1;
    } else if (a == "--mb" && i + 1 < argc) {
      mb = std::atof(argv[++i]);
    } else if (a == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_first_touch [--mb MB] [--runs N] [--quick]\n");
      return 2;
    }
  }
  if (!(mb >= 1 && mb <= 65536) || runs < 1) {
    std::fprintf(stderr, "bench_first_touch: expected --mb in [1, 65536] and --runs >= 1\n");
    return 2;
  }
  const auto bytes = static_cast<std::size_t>(mb * 1e6);
  std::vector<double> small, huge, floor;
  for (int r = 0; r < runs; ++r) {
    small.push_back(touch(bytes, smallPages, std::free).first);
    const auto [first, second] = touch(bytes, dmg::detail::allocateLarge, dmg::detail::freeLarge);
    huge.push_back(first);
    floor.push_back(second);
  }
  std::printf("First write of a %.0f MB buffer, median of %d alternating runs\n", mb, runs);
  std::printf("%-38s %12s %10s\n", "allocation", "first write", "/ floor");
  const double f = median(floor);
  std::printf("%-38s %12s %10.1f\n", "4 KiB pages (MADV_NOHUGEPAGE)",
              fmtTime(median(small)).c_str(), median(small) / f);
  std::printf("%-38s %12s %10.1f\n", "LargeBufferAllocator (MADV_HUGEPAGE)",
              fmtTime(median(huge)).c_str(), median(huge) / f);
  std::printf("%-38s %12s %10.1f\n", "second write (touched already)", fmtTime(f).c_str(), 1.0);
  std::printf("4 KiB pages / huge pages: %.1fx\n", median(small) / median(huge));
  return 0;
}
