#pragma once
// The studio's jobs (animate, regenerate) run on a fixed pool of worker threads: at most
// `workers` at once, at most `max_queued` waiting; more are refused (the server answers 503).
//
// Thread-safety: all members may be called from any thread. The destructor drops jobs still
// waiting and joins the workers after their current job.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace t2s {

class JobQueue {
 public:
  JobQueue(int workers, int max_queued);
  ~JobQueue();
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  // Queues `job`; false (and `job` dropped) when the queue is full or shutting down.
  // A job must not throw (it reports its own failure).
  bool submit(std::function<void()> job);

  int running() const;
  int queued() const;
  int workers() const { return static_cast<int>(threads_.size()); }
  int max_queued() const { return max_queued_; }

 private:
  void work();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  int max_queued_;
  int running_ = 0;
  bool stopping_ = false;
};

}  // namespace t2s
