// ThreadTeam: every index of a loop runs exactly once whatever the team's size, the team is
// reused loop after loop, a team of one runs in order on the calling thread, a gauged loop is timed
// on the calling thread and shared when long, and a throwing call neither stops the others nor
// hides which index failed first.
#include "base/thread_team.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace wmsim {
namespace {

// A call of a loop that only `threads` threads together can finish: it notes which thread runs
// it, then waits (at most 2 s) until that many calls have started.
auto meeting(std::vector<std::thread::id>& by, std::atomic<int>& arrived, int threads) {
  return [&by, &arrived, threads](int i) {
    by[static_cast<std::size_t>(i)] = std::this_thread::get_id();
    arrived.fetch_add(1);
    for (int spin = 0; spin < 2000 && arrived.load() < threads; ++spin)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  };
}

TEST(ThreadTeam, EveryIndexRunsExactlyOnceAtEverySize) {
  for (const int threads : {1, 2, 3, 4, 8}) {
    ThreadTeam team(threads);
    EXPECT_EQ(team.size(), threads);
    for (const int count : {0, 1, 2, 7, 64, 1000}) {
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
      auto f = [&](int i) { hits[static_cast<std::size_t>(i)].fetch_add(1); };
      team.for_each(count, f);
      for (int i = 0; i < count; ++i) EXPECT_EQ(hits[static_cast<std::size_t>(i)].load(), 1) << threads << " " << i;
    }
  }
}

TEST(ThreadTeam, ATeamIsReusedForManyLoopsAndEachLoopEndsBeforeTheNext) {
  ThreadTeam team(4);
  std::vector<long long> slots(16, 0);
  for (int loop = 0; loop < 2000; ++loop) {
    // Each loop reads what the previous one wrote: a loop still running would be seen.
    auto f = [&](int i) {
      auto& v = slots[static_cast<std::size_t>(i)];
      EXPECT_EQ(v, loop) << "index " << i;
      v = loop + 1;
    };
    team.for_each(16, f);
  }
  for (long long v : slots) EXPECT_EQ(v, 2000);
}

TEST(ThreadTeam, ATeamOfOneRunsInOrderOnTheCallingThread) {
  ThreadTeam team(0);  // fewer than one is one
  EXPECT_EQ(team.size(), 1);
  std::vector<int> order;
  const std::thread::id caller = std::this_thread::get_id();
  auto f = [&](int i) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  };
  team.for_each(5, f);
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(ThreadTeam, SeveralThreadsTakePartWhenEachCallWaits) {
  ThreadTeam team(3);
  std::vector<std::thread::id> by(3);
  std::atomic<int> arrived{0};
  // Every call waits (bounded) until all three have started: only three threads can finish it.
  auto f = meeting(by, arrived, 3);
  team.for_each(3, f);
  EXPECT_EQ(arrived.load(), 3);
  EXPECT_NE(by[0], by[1]);
  EXPECT_NE(by[1], by[2]);
  EXPECT_NE(by[0], by[2]);
}

TEST(ThreadTeam, AGaugedLoopIsTimedOnTheCallingThreadAndSharedWhenItIsLong) {
  ThreadTeam team(2);
  ThreadTeam::Gauge gauge;
  const std::thread::id self = std::this_thread::get_id();
  std::vector<std::thread::id> by(2);
  // The first loop is timed on this thread: 2 ms, far above what sharing costs.
  auto slow = [&](int i) {
    by[static_cast<std::size_t>(i)] = std::this_thread::get_id();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  };
  team.for_each(2, slow, gauge);
  EXPECT_EQ(by[0], self);
  EXPECT_EQ(by[1], self);
  EXPECT_TRUE(gauge.share);
  // The loops until the next timed one are shared: a loop only two threads can finish, finishes.
  std::atomic<int> arrived{0};
  auto meet = meeting(by, arrived, 2);
  team.for_each(2, meet, gauge);
  EXPECT_NE(by[0], by[1]);
  auto none = [](int) {};
  for (int k = 2; k < ThreadTeam::kMeasureEvery; ++k) team.for_each(2, none, gauge);
  // The kMeasureEvery-th loop after the timed one is timed again, on this thread.
  auto mark = [&](int i) { by[static_cast<std::size_t>(i)] = std::this_thread::get_id(); };
  by.assign(2, std::thread::id());
  team.for_each(2, mark, gauge);
  EXPECT_EQ(by[0], self);
  EXPECT_EQ(by[1], self);
}

TEST(ThreadTeam, TheLowestThrowingIndexIsRethrownAfterEveryCallRan) {
  for (const int threads : {1, 2, 4}) {
    ThreadTeam team(threads);
    std::atomic<int> ran{0};
    auto f = [&](int i) {
      ran.fetch_add(1);
      if (i == 5 || i == 17 || i == 40) throw std::runtime_error("index " + std::to_string(i));
    };
    try {
      team.for_each(50, f);
      ADD_FAILURE() << "no exception at " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "index 5") << threads << " threads";
    }
    // A team of one stops at the first throw, as a plain loop would; a larger one runs them all.
    if (threads > 1) {
      EXPECT_EQ(ran.load(), 50);
    }
    // So does a gauged loop, timed on the calling thread (round 0) or shared (round 1: a long loop
    // was timed just before).
    ThreadTeam::Gauge gauge;
    for (int round = 0; round < 2; ++round) {
      if (round == 1) {
        auto slow = [](int) { std::this_thread::sleep_for(std::chrono::milliseconds(1)); };
        team.for_each(2, slow, gauge);
        if (threads > 1) {
          EXPECT_TRUE(gauge.share);
        }
      }
      ran.store(0);
      try {
        team.for_each(50, f, gauge);
        ADD_FAILURE() << "no exception at " << threads << " threads, gauged";
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "index 5") << threads << " threads, gauged";
      }
      if (threads > 1) {
        EXPECT_EQ(ran.load(), 50);
      }
    }
    // And it is usable afterwards.
    std::atomic<int> again{0};
    auto g = [&](int) { again.fetch_add(1); };
    team.for_each(10, g);
    EXPECT_EQ(again.load(), 10);
  }
}

}  // namespace
}  // namespace wmsim
