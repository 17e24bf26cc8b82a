#include "swarmplan/sim/thread_pool.h"

#include <time.h>

#include "swarmplan/common/check.h"

namespace swarmplan::sim {

int hardwareThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

ThreadPool::ThreadPool(int threads) {
  SP_CHECK(threads >= 1, "a thread pool needs at least 1 thread, got {}", threads);
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { workerLoop(); });
}

ThreadPool::~ThreadPool() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::parallelFor(std::size_t count, const std::function<void(std::size_t)>& body) {
  if (count == 0) return;
  if (workers_.empty() || count == 1) {
    for (std::size_t i = 0; i < count; ++i) body(i);
    return;
  }
  auto batch = std::make_shared<Batch>();
  batch->body = &body;
  batch->count = count;
  {
    const std::lock_guard lock(mutex_);
    batch_ = batch;
    ++generation_;
  }
  start_cv_.notify_all();
  runBatch(*batch);
  {
    std::unique_lock lock(mutex_);
    done_cv_.wait(lock, [&] { return batch->done.load(std::memory_order_acquire) == count; });
    batch_.reset();
  }
  if (batch->error) std::rethrow_exception(batch->error);
}

void ThreadPool::runBatch(Batch& batch) {
  for (;;) {
    const std::size_t i = batch.next.fetch_add(1, std::memory_order_relaxed);
    if (i >= batch.count) return;
    try {
      (*batch.body)(i);
    } catch (...) {
      const std::lock_guard lock(batch.error_mutex);
      if (!batch.error || i < batch.error_index) {
        batch.error = std::current_exception();
        batch.error_index = i;
      }
    }
    if (batch.done.fetch_add(1, std::memory_order_acq_rel) + 1 == batch.count) {
      // The last index: wake the caller (under the mutex, so the wake-up cannot be missed).
      const std::lock_guard lock(mutex_);
      done_cv_.notify_one();
    }
  }
}

void ThreadPool::workerLoop() {
  std::uint64_t seen = 0;
  for (;;) {
    std::shared_ptr<Batch> batch;
    {
      std::unique_lock lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      batch = batch_;
    }
    if (batch) runBatch(*batch);
  }
}

}  // namespace swarmplan::sim
