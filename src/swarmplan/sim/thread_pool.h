// The simulator's worker threads (the only threads of a simulation run; the planning core has
// none): a fixed pool that runs the independent per-drone work of one control period at a time.
//
// parallelFor(count, body) calls body(0) .. body(count - 1), each exactly once, on the calling
// thread and the pool's workers, and returns when every call has returned. The calls must be
// independent (each index touches only its own data); which thread runs which index is not
// defined, so nothing a call computes may depend on it. If calls throw, every call still runs
// and the exception of the lowest index is rethrown on the calling thread (the one a sequential
// loop would have met first).
//
// Scoped: the workers are started by the constructor and joined by the destructor, so no thread
// outlives the run that made the pool (the benchmark runner forks worker processes between runs;
// a fork only copies the forking thread).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace swarmplan::sim {

/// The number of hardware threads (std::thread::hardware_concurrency), at least 1.
[[nodiscard]] int hardwareThreads();

/// CPU time consumed by the calling thread, seconds (CLOCK_THREAD_CPUTIME_ID): the clock that
/// charges measured planning time when threads share cores (docs/design.md, "Parallel
/// simulation").
[[nodiscard]] double threadCpuSeconds();

class ThreadPool {
 public:
  /// `threads` >= 1 threads in all, the caller of parallelFor included (threads - 1 workers).
  /// Throws UsageError for threads < 1.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  [[nodiscard]] int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs body(i) for every i in [0, count) (see the file comment). Fewer than two calls, or a
  /// pool of one thread, run in order on the calling thread. Not reentrant: body must not call
  /// parallelFor of the same pool.
  void parallelFor(std::size_t count, const std::function<void(std::size_t)>& body);

 private:
  /// One parallelFor call. Workers hold it by shared_ptr: one that wakes after the caller took
  /// every index itself finds nothing left and never touches `body`. The caller returns only once
  /// every index is done, never waiting for a worker to wake up (on loaded cores that can take a
  /// time slice).
  struct Batch {
    const std::function<void(std::size_t)>* body = nullptr;
    std::size_t count = 0;
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::mutex error_mutex;
    std::size_t error_index = 0;
    std::exception_ptr error;
  };

  void workerLoop();
  /// Takes indices of `batch` until none is left.
  void runBatch(Batch& batch);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  std::shared_ptr<Batch> batch_;  // the current batch (under mutex_)
  std::uint64_t generation_ = 0;  // batches started (under mutex_)
  bool stop_ = false;
};

}  // namespace swarmplan::sim
