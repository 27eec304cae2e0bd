#include "comms/delivery_queue.hpp"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "comms/network.hpp"

namespace wmsim {
namespace {

TEST(DeliveryQueue, EmptyQueueHasNothingDue) {
  DeliveryQueue<int> q;
  DeliveryQueue<int>::Item item;
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.next_arrival(), kNeverNs);
  EXPECT_FALSE(q.pop_due(kNeverNs, item));
}

TEST(DeliveryQueue, ReleasesByArrivalThenPushOrder) {
  DeliveryQueue<std::string> q;
  q.push(300, 1, "c");
  q.push(100, 2, "a1");
  q.push(200, 0, "b");
  q.push(100, 0, "a2");
  q.push(100, 1, "a3");
  EXPECT_EQ(q.size(), 5u);
  EXPECT_EQ(q.next_arrival(), 100);
  DeliveryQueue<std::string>::Item item;
  EXPECT_FALSE(q.pop_due(99, item));
  std::vector<std::string> order;
  while (q.pop_due(200, item)) order.push_back(item.payload);
  EXPECT_EQ(order, (std::vector<std::string>{"a1", "a2", "a3", "b"}));
  EXPECT_EQ(q.next_arrival(), 300);
  ASSERT_TRUE(q.pop_due(300, item));
  EXPECT_EQ(item.payload, "c");
  EXPECT_EQ(item.receiver, 1);
  EXPECT_TRUE(q.empty());
}

TEST(DeliveryQueue, ManyTiesComeOutTheSameWayEveryTime) {
  // Arrivals drawn from only 20 distinct values, so that most items tie.
  auto drain = [](std::uint64_t seed) {
    DeliveryQueue<int> q;
    Rng rng(seed, "queue_test");
    for (int i = 0; i < 5000; ++i) q.push(static_cast<TimeNs>(rng.below(20)), static_cast<RobotId>(rng.below(3)), i);
    std::vector<DeliveryQueue<int>::Item> out;
    DeliveryQueue<int>::Item item;
    while (q.pop_due(kNeverNs - 1, item)) out.push_back(item);
    return out;
  };
  const auto a = drain(1), b = drain(1);
  ASSERT_EQ(a.size(), 5000u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].payload, b[i].payload);
    if (i > 0) {
      ASSERT_LE(a[i - 1].arrival_ns, a[i].arrival_ns);
      // Ties in push order (payload = push index).
      if (a[i - 1].arrival_ns == a[i].arrival_ns) {
        ASSERT_LT(a[i - 1].payload, a[i].payload);
      }
    }
  }
}

TEST(DeliveryQueue, ABroadcastIsStoredOnceAndItsStorageReusedOnceEveryReceiverReleasedIt) {
  DeliveryQueue<std::string> q;
  const std::vector<Delivery> to_three = {{1, LinkState::good, true, 10},
                                          {2, LinkState::good, true, 12},
                                          {3, LinkState::bad, false, kNeverNs},
                                          {4, LinkState::good, true, 11}};
  q.push(to_three, std::string("hello"));
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.stored_payloads(), 1u);
  std::vector<DeliveryQueue<std::string>::Arrival> got;
  DeliveryQueue<std::string>::Arrival a;
  while (q.pop_due_shared(20, a)) got.push_back(a);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].receiver, 1);
  EXPECT_EQ(got[1].receiver, 4);
  EXPECT_EQ(got[2].receiver, 2);
  for (const auto& g : got) {
    EXPECT_EQ(g.slot, got[0].slot);
    EXPECT_EQ(q.payload(g), "hello");
  }
  q.release(got[0]);
  q.release(got[1]);
  EXPECT_EQ(q.stored_payloads(), 1u);  // the third still reads it
  EXPECT_EQ(q.payload(got[2]), "hello");
  q.release(got[2]);
  EXPECT_EQ(q.stored_payloads(), 0u);
  // The next broadcast (arriving later, as a run's do) takes the freed slot; pop_due hands out
  // its own copy.
  std::vector<Delivery> later = to_three;
  for (Delivery& d : later)
    if (d.delivered) d.arrival_ns += 100;
  q.push(later, std::string("again"));
  DeliveryQueue<std::string>::Item item;
  ASSERT_TRUE(q.pop_due(120, item));
  EXPECT_EQ(item.payload, "again");
  EXPECT_EQ(q.stored_payloads(), 1u);
  while (q.pop_due(120, item)) EXPECT_EQ(item.payload, "again");
  EXPECT_EQ(q.stored_payloads(), 0u);
}

TEST(DeliveryQueue, MoveOnlyPayloads) {
  DeliveryQueue<std::unique_ptr<int>> q;
  q.push(5, 0, std::make_unique<int>(7));
  DeliveryQueue<std::unique_ptr<int>>::Item item;
  ASSERT_TRUE(q.pop_due(5, item));
  ASSERT_TRUE(item.payload);
  EXPECT_EQ(*item.payload, 7);
}

// A message identified by its sender and sequence number.
struct Sent {
  RobotId sender = 0;
  int index = 0;
  TimeNs t_ns = 0;
};

TEST(DeliveryQueue, DeliversEveryMessageOnceInArrivalOrderThroughTheBadNetwork) {
  // Three robots broadcast every 30 ms in the bad state (wide latencies, 65 % loss) while the
  // queue is drained every millisecond, as a run loop would.
  NetworkParams p;
  p.condition = NetworkCondition::custom;
  p.good_fraction = 0.0;
  Network net(p, 3, 31);
  DeliveryQueue<Sent> q;
  std::vector<Delivery> out;
  std::map<std::pair<int, RobotId>, TimeNs> expected;  // (message, receiver) -> arrival
  std::map<std::pair<int, RobotId>, int> seen;
  TimeNs last_arrival_ns = 0;
  std::uint64_t last_seq = 0;
  int index = 0;
  DeliveryQueue<Sent>::Item item;
  const TimeNs end_ns = 120 * kNsPerSecond;
  for (TimeNs now_ns = 0; now_ns < end_ns + 2 * kNsPerSecond; now_ns += kNsPerMs) {
    if (now_ns < end_ns && now_ns % (30 * kNsPerMs) == 0) {
      for (RobotId s = 0; s < 3; ++s, ++index) {
        net.send(s, now_ns, out);
        for (const Delivery& d : out) {
          if (d.delivered) expected[{index, d.receiver}] = d.arrival_ns;
        }
        q.push(out, Sent{s, index, now_ns});
      }
    }
    while (q.pop_due(now_ns, item)) {
      ASSERT_LE(item.arrival_ns, now_ns);
      ASSERT_GT(item.arrival_ns, item.payload.t_ns);
      ASSERT_NE(item.receiver, item.payload.sender);
      ASSERT_TRUE(item.arrival_ns > last_arrival_ns || (item.arrival_ns == last_arrival_ns && item.seq > last_seq));
      last_arrival_ns = item.arrival_ns;
      last_seq = item.seq;
      const auto key = std::make_pair(item.payload.index, item.receiver);
      ASSERT_EQ(item.arrival_ns, expected.at(key));
      ++seen[key];
    }
  }
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(seen.size(), expected.size());
  for (const auto& [key, count] : seen) ASSERT_EQ(count, 1);
  // About 35 % of 2 x 12000 message-receiver pairs get through.
  EXPECT_GT(expected.size(), 7000u);
}

}  // namespace
}  // namespace wmsim
