#include "estimators/lag_buffer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "base/rng.hpp"
#include "estimators/ball_kf.hpp"

namespace wmsim {
namespace {

using KfBuffer = LagBuffer<BallKf::State, BallKf::Measurement>;

struct Sample {
  TimeNs t;
  Vec2 z;
};

std::vector<Sample> ball_track(int n, std::uint64_t seed) {
  Rng rng(seed, "track");
  std::vector<Sample> out;
  Vec2 p{0.0, 0.0}, v{0.5, 0.2};
  for (int k = 0; k < n; ++k) {
    v += Vec2{0.05 * rng.normal(), 0.05 * rng.normal()};
    p += 0.03 * v;
    out.push_back({k * 30 * kNsPerMs, {p.x + 0.1 * rng.normal(), p.y + 0.1 * rng.normal()}});
  }
  return out;
}

TEST(LagBuffer, OutOfOrderGivesTheInOrderKalmanState) {
  const BallKfParams kp;
  const BallKf kf(kp);
  auto apply = [&](BallKf::State& s, const BallKf::Measurement& m, TimeNs t) { kf.apply(s, m, t); };
  const auto track = ball_track(60, 1);

  HistoryParams hp;
  hp.max_count = 100;
  hp.max_age = 100.0;
  KfBuffer in_order(hp, {});
  for (const auto& s : track) EXPECT_EQ(in_order.insert(s.t, {s.z}, apply), KfBuffer::Outcome::appended);

  // Each measurement delayed by a random 0 to 8 periods, as a network would.
  Rng rng(2, "delay");
  std::vector<std::pair<TimeNs, std::size_t>> arrivals;
  for (std::size_t i = 0; i < track.size(); ++i) {
    arrivals.push_back({track[i].t + static_cast<TimeNs>(rng.below(9)) * 30 * kNsPerMs, i});
  }
  std::stable_sort(arrivals.begin(), arrivals.end());
  KfBuffer shuffled(hp, {});
  int late = 0;
  for (const auto& [arrival, i] : arrivals) {
    late += shuffled.insert(track[i].t, {track[i].z}, apply) == KfBuffer::Outcome::inserted;
  }
  EXPECT_GT(late, 10);  // the order really was mixed
  EXPECT_EQ(shuffled.stats().dropped, 0u);
  EXPECT_EQ(shuffled.stats().late, static_cast<std::uint64_t>(late));
  const auto& a = in_order.latest();
  const auto& b = shuffled.latest();
  EXPECT_EQ(a.t, b.t);
  EXPECT_LT((a.x - b.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.P - b.P).cwiseAbs().maxCoeff(), 1e-9);
  // Every stored state equals the in-order one at the same place.
  for (std::size_t i = 0; i < track.size(); ++i) {
    EXPECT_LT((in_order.entry(i).state.x - shuffled.entry(i).state.x).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(LagBuffer, MeasurementOlderThanTheHistoryIsDroppedAndCounted) {
  const BallKfParams kp;
  const BallKf kf(kp);
  auto apply = [&](BallKf::State& s, const BallKf::Measurement& m, TimeNs t) { kf.apply(s, m, t); };
  HistoryParams hp;
  hp.max_count = 5;
  hp.max_age = 100.0;
  KfBuffer buf(hp, {});
  const auto track = ball_track(20, 3);
  for (const auto& s : track) buf.insert(s.t, {s.z}, apply);
  ASSERT_EQ(buf.size(), 5u);
  // The state after entry 14 is the base: a measurement at 14's stamp or later is still usable.
  EXPECT_EQ(buf.earliest_accepted(), track[14].t);
  const BallKf::State before = buf.latest();
  EXPECT_EQ(buf.insert(track[13].t, {{9.0, 9.0}}, apply), KfBuffer::Outcome::dropped);
  EXPECT_EQ(buf.insert(track[2].t, {{9.0, 9.0}}, apply), KfBuffer::Outcome::dropped);
  EXPECT_EQ(buf.stats().dropped, 2u);
  EXPECT_EQ(buf.size(), 5u);
  EXPECT_EQ(buf.latest().x, before.x);  // the latest estimate is unchanged
  // One between the base and the oldest entry is used and replays all five.
  const auto replayed = buf.stats().replayed;
  EXPECT_EQ(buf.insert(track[14].t + kNsPerMs, {track[14].z}, apply), KfBuffer::Outcome::inserted);
  EXPECT_EQ(buf.stats().replayed - replayed, 5u);
  EXPECT_NE(buf.latest().x, before.x);
  EXPECT_EQ(buf.size(), 5u);
}

TEST(LagBuffer, CountAndAgeBoundsHold) {
  const BallKfParams kp;
  const BallKf kf(kp);
  auto apply = [&](BallKf::State& s, const BallKf::Measurement& m, TimeNs t) { kf.apply(s, m, t); };
  HistoryParams hp;
  hp.max_count = 7;
  hp.max_age = 0.1;  // 100 ms: at most 4 entries 30 ms apart
  KfBuffer buf(hp, {});
  Rng rng(4, "bounds");
  const auto track = ball_track(200, 5);
  for (const auto& s : track) {
    // Late duplicates in between, up to 5 periods back: those beyond the age bound are dropped.
    buf.insert(s.t, {s.z}, apply);
    buf.insert(s.t - static_cast<TimeNs>(rng.below(6)) * 30 * kNsPerMs, {s.z}, apply);
    ASSERT_LE(buf.size(), 7u);
    ASSERT_LE(buf.entry(buf.size() - 1).t - buf.entry(0).t, seconds_to_ns(hp.max_age));
    for (std::size_t i = 1; i < buf.size(); ++i) ASSERT_LE(buf.entry(i - 1).t, buf.entry(i).t);
  }
  EXPECT_GT(buf.stats().dropped, 0u);

  // Count bound alone.
  hp.max_age = 1e6;
  KfBuffer by_count(hp, {});
  for (const auto& s : track) by_count.insert(s.t, {s.z}, apply);
  EXPECT_EQ(by_count.size(), 7u);
  EXPECT_EQ(by_count.entry(0).t, track[193].t);
}

// A filter whose state is the list of what it was fed, in order.
struct Log {
  std::vector<int> ids;
};
struct Tagged {
  int id = 0;
  int weight = 1;
};

TEST(LagBuffer, EqualStampsKeepArrivalOrderAndMergeReplaysFromThere) {
  HistoryParams hp;
  hp.max_count = 10;
  hp.max_age = 10.0;
  LagBuffer<Log, Tagged> buf(hp, {});
  auto apply = [](Log& s, const Tagged& m, TimeNs) { s.ids.push_back(m.id * m.weight); };
  buf.insert(10, {1}, apply);
  buf.insert(30, {3}, apply);
  buf.insert(20, {2}, apply);
  buf.insert(20, {4}, apply);  // same stamp as 2: after it
  buf.insert(5, {5}, apply);
  EXPECT_EQ(buf.latest().ids, (std::vector<int>{5, 1, 2, 4, 3}));
  // A merge into the entry at 30 multiplies its weight and recomputes from it.
  auto merge = [](Tagged& stored, const Tagged& m) { stored.weight += m.weight; };
  EXPECT_EQ((buf.insert_or_merge(30, {3}, merge, apply)), (LagBuffer<Log, Tagged>::Outcome::merged));
  EXPECT_EQ(buf.latest().ids, (std::vector<int>{5, 1, 2, 4, 6}));
  EXPECT_EQ((buf.insert_or_merge(40, {7}, merge, apply)), (LagBuffer<Log, Tagged>::Outcome::appended));
  EXPECT_EQ(buf.size(), 6u);
  // Merging into an earlier entry replays every entry after it.
  const auto replayed = buf.stats().replayed;
  buf.insert_or_merge(10, {1}, merge, apply);
  EXPECT_EQ(buf.latest().ids, (std::vector<int>{5, 2, 2, 4, 6, 7}));
  EXPECT_EQ(buf.stats().replayed - replayed, 4u);
}

TEST(LagBuffer, ResetForgetsTheHistory) {
  HistoryParams hp;
  hp.max_count = 2;
  LagBuffer<Log, Tagged> buf(hp, {});
  auto apply = [](Log& s, const Tagged& m, TimeNs) { s.ids.push_back(m.id); };
  for (int i = 0; i < 5; ++i) buf.insert(i, {i}, apply);
  EXPECT_EQ(buf.earliest_accepted(), 2);
  buf.reset({});
  EXPECT_EQ(buf.size(), 0u);
  EXPECT_TRUE(buf.latest().ids.empty());
  EXPECT_EQ(buf.insert(0, {9}, apply), (LagBuffer<Log, Tagged>::Outcome::appended));
}

}  // namespace
}  // namespace wmsim
