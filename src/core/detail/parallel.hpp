// parallelFor: split [0, n) into contiguous chunks over the hardware threads (private).
#pragma once

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace dmg::detail {

inline unsigned workerCount() {
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : hw;
}

/// Calls body(begin, end) on disjoint chunks covering [0, n), from up to workerCount()
/// threads; rethrows the first exception a chunk threw.
template <class Body>
void parallelFor(long n, Body&& body, unsigned maxThreads = 0) {
  if (n <= 0) return;
  unsigned threads = maxThreads ? maxThreads : workerCount();
  threads = static_cast<unsigned>(std::min<long>(threads, n));
  if (threads <= 1) {
    body(0L, n);
    return;
  }
  std::exception_ptr error;
  std::mutex errorMutex;
  std::vector<std::thread> pool;
  const long chunk = (n + threads - 1) / threads;
  for (unsigned t = 0; t < threads; ++t) {
    const long begin = t * chunk, end = std::min(n, begin + chunk);
    if (begin >= end) break;
    pool.emplace_back([&, begin, end] {
      try {
        body(begin, end);
      } catch (...) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace dmg::detail
