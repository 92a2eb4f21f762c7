// A fixed set of worker threads that run the parts of one parallel phase (a
// phase of the step) and return when all are done. The caller runs part 0 itself, so a
// pool of T threads has T - 1 workers. Parts are assigned to threads by index,
// never by who is free first, so results are the same on every run.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace granular {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // Runs part(k) for k = 0 .. size() - 1, part 0 on the calling thread.
  void run(const std::function<void(int)>& part);

 private:
  void work(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* job_ = nullptr;  // published by generation_
  std::atomic<long long> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace granular
