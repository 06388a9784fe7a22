// ParallelFor: runs fn(i) for i in [0, n) on up to `threads` threads (0: one
// per hardware thread), the calling thread among them, fewer if the system
// cannot create them. Each index runs exactly once; results must go to
// per-index slots, so the outcome never depends on the thread count. An
// exception from fn stops the loop and is rethrown on the calling thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <numeric>
#include <system_error>
#include <thread>
#include <vector>

namespace vdpm {

inline void ParallelFor(size_t n, unsigned threads, const std::function<void(size_t)>& fn) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<size_t>(threads, n));
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;  // the first exception of any fn, rethrown here
  auto work = [&] {
    try {
      for (size_t i; (i = next.fetch_add(1)) < n;) fn(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = n;
    }
  };
  // The calling thread is one of the workers. A thread the system refuses
  // (a memory or process limit) is one fewer: the others take its share.
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  try {
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  } catch (const std::system_error&) {
  }
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

// ParallelFor over `order`: fn(order[i]) for every i, handed out in that order.
inline void ParallelForInOrder(const std::vector<size_t>& order, unsigned threads,
                               const std::function<void(size_t)>& fn) {
  ParallelFor(order.size(), threads, [&](size_t i) { fn(order[i]); });
}

// The indices of `work` from the most work to the least (equal work in index
// order). Handed out in this order (ParallelForInOrder), the last job each
// thread takes is a short one.
inline std::vector<size_t> LargestFirst(const std::vector<uint64_t>& work) {
  std::vector<size_t> order(work.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return work[a] > work[b]; });
  return order;
}

}  // namespace vdpm
