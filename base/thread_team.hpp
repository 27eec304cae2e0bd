#pragma once
// A fixed team of threads that share out the indices 0..count-1 of a loop whose iterations are
// independent: the calling thread and size() - 1 workers started once and kept for the team's
// life, so that a loop run once per period allocates nothing and starts no thread. Which thread
// runs an index is not fixed; a loop whose iterations touch disjoint state therefore computes the
// same whatever the team's size. A team of one runs the loop in the calling thread, in order.
// Between loops a worker spins for a short while (kSpin) before it sleeps, and so does the caller
// waiting for the workers: loops run once or twice per period of a run start far more often than
// a sleeping thread wakes.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace wmsim {

class ThreadTeam {
 public:
  // threads >= 1 (fewer is taken as 1).
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls fn(i) for every i in [0, count) and returns when every call has returned. When calls
  // throw, the exception of the lowest such i is rethrown here: a team of one stops there, as a
  // plain loop does; a larger team lets every other call run first.
  template <class F>
  void for_each(int count, F& fn) {
    if (workers_.empty() || count <= 1) {
      for (int i = 0; i < count; ++i) fn(i);
      return;
    }
    run(
        count, [](void* f, int i) { (*static_cast<F*>(f))(i); }, &fn);
  }

  // A loop's own measure of whether sharing it pays: waking the workers and waiting for the last
  // costs some microseconds, more than a short loop gains. for_each(count, fn, gauge) runs every
  // kMeasureEvery-th loop on the calling thread alone and times it; the loops until the next are
  // shared only if it took longer than kWorthSharing. In a team of more than one, either way every
  // call runs and the lowest index's exception is rethrown, as for a shared loop, so only the time
  // differs. A gauge made with `always` true shares every loop, as for_each(count, fn) does.
  struct Gauge {
    bool always = false;     ///< share every loop, untimed
    int until_measured = 0;  ///< loops left before the next timed one
    bool share = false;
  };
  static constexpr int kMeasureEvery = 64;
  // On the 2-core machine of docs/performance.md a 2-thread team gains from loops of about 15 us
  // up (the world-model updates of 3 robots under U, about 30 us, gain; under UK, 10-16 us, break
  // even).
  static constexpr std::chrono::microseconds kWorthSharing{15};

  template <class F>
  void for_each(int count, F& fn, Gauge& gauge) {
    if (workers_.empty() || count <= 1 || gauge.always) {
      for_each(count, fn);
      return;
    }
    if (gauge.until_measured > 0) {
      --gauge.until_measured;
      if (gauge.share) {
        for_each(count, fn);
      } else {
        run_here(count, fn);
      }
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    run_here(count, fn);
    gauge.share = std::chrono::steady_clock::now() - start > kWorthSharing;
    gauge.until_measured = kMeasureEvery - 1;
  }

 private:
  using Call = void (*)(void*, int);
  static constexpr std::chrono::microseconds kSpin{200};
  void run(int count, Call call, void* context);
  // Every call on this thread, in order; then the lowest index's exception, if any.
  template <class F>
  static void run_here(int count, F& fn) {
    std::exception_ptr first;
    for (int i = 0; i < count; ++i) {
      try {
        fn(i);
      } catch (...) {
        if (!first) first = std::current_exception();
      }
    }
    if (first) std::rethrow_exception(first);
  }
  void work();
  void worker_loop();
  void stop();  // ends and joins the workers

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  std::atomic<unsigned long long> generation_{0};  // one per loop, changed under mutex_
  std::atomic<int> busy_{0};                       // workers still in the current loop
  bool stopping_ = false;                          // under mutex_
  Call call_ = nullptr;
  void* context_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
  int error_index_ = 0;  // under mutex_: the lowest index that threw, count_ if none
  std::exception_ptr error_;
};

}  // namespace wmsim
