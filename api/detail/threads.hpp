#pragma once
// The thread count of one engine call (private to api/): OpenMP's count for the calling thread
// set for the call's parallel regions and put back after it, so that the host's own OpenMP code
// on that thread keeps its setting.
namespace icetraj::api::detail {

class ScopedThreads {
 public:
  /// n > 0: n threads for the call; otherwise setThreads()'s count, or OpenMP's as it is.
  explicit ScopedThreads(int n);
  ~ScopedThreads();
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;
  /// The count the call runs with.
  int count() const { return count_; }

 private:
  int saved_ = 0;  // the calling thread's count before (0: not changed)
  int count_ = 0;
};

}  // namespace icetraj::api::detail
