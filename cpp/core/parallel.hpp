// Thin OpenMP helpers; everything still compiles and runs without OpenMP.
#pragma once

#if defined(_OPENMP)
#include <omp.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>

namespace edacsph {

inline int max_threads() {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

inline void set_threads(int n) {
#if defined(_OPENMP)
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

// Inside a parallel region: this thread's number and the team size (0 and 1 outside or without
// OpenMP).
inline int thread_num() {
#if defined(_OPENMP)
  return omp_get_thread_num();
#else
  return 0;
#endif
}

inline int num_threads() {
#if defined(_OPENMP)
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// Thread t's contiguous share [begin, end) of n items split evenly among T threads, as a static
// schedule splits them (shares differ by at most one item).
struct Share {
  std::int64_t begin, end;
};
inline Share thread_share(std::int64_t n, int t, int T) { return {n * t / T, n * (t + 1) / T}; }

// Blocks 0..n-1 shared out among the threads of the next parallel region with affinity and
// stealing: thread t first takes the blocks of its own contiguous range, [n t/T, n (t+1)/T), in
// order, as a static schedule would give them (so the same thread keeps meeting the same data from
// one loop and one step to the next); a thread that has finished its range then takes the blocks
// left in the others'. With a static schedule every loop waits for the slower thread: the halves
// of a neighbour list need not cost the same (rows differ in length), and on a shared host one
// core can run slower than the other.
// Which thread runs a block never changes a result here: every block writes only its own outputs.
// Construct just before the region (no allocation); every thread of the region calls run().
class AffineBlocks {
 public:
  explicit AffineBlocks(std::int64_t nblocks) : n_(nblocks), T_(std::clamp(max_threads(), 1, kMax)) {
    for (int t = 0; t < T_; ++t) next_[static_cast<std::size_t>(t)].v.store(first(t), std::memory_order_relaxed);
  }
  template <class F>
  void run(F&& body) {
    const int me = thread_num() % T_;
    for (int k = 0; k < T_; ++k) {
      const int v = (me + k) % T_;
      const std::int64_t end = first(v + 1);
      auto& next = next_[static_cast<std::size_t>(v)].v;
      for (std::int64_t b = next.fetch_add(1, std::memory_order_relaxed); b < end;
           b = next.fetch_add(1, std::memory_order_relaxed))
        body(b);
    }
  }

 private:
  static constexpr int kMax = 64;
  struct alignas(64) Counter {
    std::atomic<std::int64_t> v{0};
  };
  std::int64_t first(int t) const { return thread_share(n_, t, T_).begin; }
  std::int64_t n_;
  int T_;
  std::array<Counter, kMax> next_{};
};

inline bool have_openmp() {
#if defined(_OPENMP)
  return true;
#else
  return false;
#endif
}

}  // namespace edacsph
