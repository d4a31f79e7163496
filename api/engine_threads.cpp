// The embedding layer's thread count (api/engine.hpp: setThreads) and its use by one call.
#include <omp.h>

#include <atomic>
#include <string>

#include "api/detail/threads.hpp"
#include "api/engine.hpp"

namespace icetraj::api {

namespace {
std::atomic<int> g_threads{0};  // process-wide: every thread's calls use it
}  // namespace

void setThreads(int threads) {
  if (threads < 0) throw InputError("threads = " + std::to_string(threads) + ": must be >= 0 (0: OpenMP's count)");
  g_threads.store(threads, std::memory_order_relaxed);
}

int threads() { return g_threads.load(std::memory_order_relaxed); }

namespace detail {

ScopedThreads::ScopedThreads(int n) {
  const int want = n > 0 ? n : threads();
  if (want > 0) {
    saved_ = omp_get_max_threads();
    omp_set_num_threads(want);
  }
  count_ = omp_get_max_threads();
}

ScopedThreads::~ScopedThreads() {
  if (saved_ > 0) omp_set_num_threads(saved_);
}

}  // namespace detail
}  // namespace icetraj::api
