// The bounded worker pool: at most `workers` jobs at once, at most `max_queued` waiting.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>

#include "think2sing/server/job-queue.h"

namespace t2s {
namespace {

// A gate the test opens; jobs wait at it.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  int waiting = 0;
  void pass() {
    std::unique_lock lock(m);
    ++waiting;
    cv.notify_all();
    cv.wait(lock, [&] { return open; });
  }
  void wait_for_waiting(int n) {
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return waiting >= n; });
  }
  void release() {
    std::lock_guard lock(m);
    open = true;
    cv.notify_all();
  }
};

TEST(JobQueue, RunsAtMostWorkersAtOnceAndRefusesBeyondTheQueue) {
  Gate gate;
  std::atomic<int> done{0};
  {
    JobQueue q(2, 1);
    auto job = [&] {
      gate.pass();
      ++done;
    };
    EXPECT_TRUE(q.submit(job));
    EXPECT_TRUE(q.submit(job));
    gate.wait_for_waiting(2);  // both workers busy
    EXPECT_EQ(q.running(), 2);
    EXPECT_TRUE(q.submit(job));   // waits
    EXPECT_EQ(q.queued(), 1);
    EXPECT_FALSE(q.submit(job));  // beyond the queue
    gate.release();
    while (done.load() < 3) std::this_thread::yield();
    EXPECT_TRUE(q.submit([&] { ++done; }));  // room again
    while (done.load() < 4) std::this_thread::yield();
  }
  EXPECT_EQ(done.load(), 4);
}

TEST(JobQueue, ZeroQueueAcceptsOnlyWhatAWorkerCanStartNow) {
  Gate gate;
  JobQueue q(1, 0);
  EXPECT_TRUE(q.submit([&] { gate.pass(); }));
  gate.wait_for_waiting(1);
  EXPECT_FALSE(q.submit([] {}));
  gate.release();
}

TEST(JobQueue, DestructorDropsWaitingJobsAndJoins) {
  Gate gate;
  std::atomic<int> ran{0};
  {
    JobQueue q(1, 4);
    q.submit([&] {
      gate.pass();
      ++ran;
    });
    gate.wait_for_waiting(1);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(q.submit([&] { ++ran; }));
    std::thread opener([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      gate.release();
    });
    opener.detach();
  }
  // the running job finished; at most the ones a worker picked up before stopping ran too
  EXPECT_GE(ran.load(), 1);
  EXPECT_LE(ran.load(), 4);
}

}  // namespace
}  // namespace t2s
