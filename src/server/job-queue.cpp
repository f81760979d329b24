#include "think2sing/server/job-queue.h"

#include <algorithm>

namespace t2s {

JobQueue::JobQueue(int workers, int max_queued) : max_queued_(std::max(0, max_queued)) {
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this] { work(); });
}

JobQueue::~JobQueue() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    jobs_.clear();
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

bool JobQueue::submit(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    // Jobs beyond the idle workers wait; at most max_queued_ of them.
    const int idle = static_cast<int>(threads_.size()) - running_;
    if (stopping_ || static_cast<int>(jobs_.size()) >= idle + max_queued_) return false;
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
  return true;
}

int JobQueue::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

int JobQueue::queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(jobs_.size());
}

void JobQueue::work() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (stopping_) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++running_;
    }
    job();
    std::lock_guard lock(mutex_);
    --running_;
  }
}

}  // namespace t2s
