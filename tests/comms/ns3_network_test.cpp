// network.model ns3 (comms/ns3_network.hpp): the behaviours the physics of the channel demands,
// on stations held where the test puts them.
#include "comms/ns3_network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace wmsim {
namespace {

constexpr TimeNs kPeriod = 30 * kNsPerMs;

struct Outcome {
  std::size_t messages = 0, deliveries = 0, lost = 0;
  double mean_latency_s = 0.0;
  std::vector<SettledMessage> settled;
  bool arrived_before_sent = false;
};

// Every robot broadcasts every period for `periods` periods, from fixed positions; every message
// settled at the end.
Outcome exchange(const NetworkParams& p, const std::vector<Vec2>& at, int periods, std::uint64_t seed = 1,
                 std::size_t bytes = 120) {
  FieldParams field;
  const int n = static_cast<int>(at.size());
  Ns3Network wifi(p, field, n, seed);
  Outcome o;
  std::vector<Ns3Arrival> arrivals;
  std::vector<TimeNs> sent;
  SettledMessage s;
  double latency_sum = 0.0;
  for (int k = 0; k <= periods; ++k) {
    const TimeNs t = k * kPeriod;
    arrivals.clear();
    wifi.advance(t, at, arrivals);
    for (const Ns3Arrival& a : arrivals) {
      if (a.arrival_ns < sent[a.message]) o.arrived_before_sent = true;
      EXPECT_LE(a.arrival_ns, t);
    }
    while (wifi.pop_settled(t, s)) o.settled.push_back(s);
    if (k == periods) break;
    for (RobotId i = 0; i < n; ++i) {
      TeammateMessage m;
      m.sender = i;
      EXPECT_EQ(wifi.send(m, t, bytes), sent.size());
      sent.push_back(t);
    }
  }
  wifi.finish();
  while (wifi.pop_settled(kNeverNs, s)) o.settled.push_back(s);
  o.messages = sent.size();
  for (const SettledMessage& m : o.settled) {
    for (const Delivery& d : m.deliveries) {
      if (!d.delivered) {
        ++o.lost;
        continue;
      }
      ++o.deliveries;
      latency_sum += to_seconds(d.arrival_ns - m.sent_ns);
    }
  }
  o.mean_latency_s = o.deliveries ? latency_sum / static_cast<double>(o.deliveries) : 0.0;
  return o;
}

NetworkParams ns3_params() {
  NetworkParams p;
  p.model = NetworkModel::ns3;
  return p;
}

double loss_of(const Outcome& o) { return static_cast<double>(o.lost) / static_cast<double>(o.lost + o.deliveries); }

TEST(Ns3Network, EveryMessageSettlesOnceInSendOrderAndNothingArrivesBeforeItIsSent) {
  const std::vector<Vec2> at{{0, 0}, {2, 0}, {0, 2}};
  const Outcome o = exchange(ns3_params(), at, 300);
  EXPECT_FALSE(o.arrived_before_sent);
  ASSERT_EQ(o.settled.size(), o.messages);
  for (std::size_t i = 0; i < o.settled.size(); ++i) {
    const SettledMessage& m = o.settled[i];
    EXPECT_EQ(m.message, i);
    EXPECT_EQ(m.sender, static_cast<RobotId>(i % 3));
    ASSERT_EQ(m.deliveries.size(), 2u);
    for (const Delivery& d : m.deliveries) {
      EXPECT_NE(d.receiver, m.sender);
      EXPECT_EQ(d.state, LinkState::ns3);
      if (d.delivered) {
        EXPECT_GT(d.arrival_ns, m.sent_ns);
        // An idle channel at 2 m: the jitter (at most 1 ms) and one frame's air time.
        EXPECT_LT(d.arrival_ns - m.sent_ns, 5 * kNsPerMs);
      } else {
        EXPECT_EQ(d.arrival_ns, kNeverNs);
      }
    }
  }
  // Three stations a few metres apart on an idle channel: most broadcasts arrive (the losses are
  // collisions of broadcasts that left within the same slot).
  EXPECT_LT(loss_of(o), 0.15);
}

TEST(Ns3Network, LatencyAndLossGrowWithTheBackgroundLoad) {
  const std::vector<Vec2> at{{0, 0}, {3, 0}, {0, 3}};
  double last_latency = 0.0, last_loss = -1.0, idle_latency = 0.0;
  for (const int stations : {0, 2, 6}) {
    NetworkParams p = ns3_params();
    p.ns3.background.stations = stations;
    p.ns3.background.rate = 400.0;  // 1000-byte broadcasts: 3.2 Mbit/s each at 6.5 Mbit/s
    const Outcome o = exchange(p, at, 200);
    EXPECT_GT(o.mean_latency_s, last_latency) << stations << " stations";
    EXPECT_GT(loss_of(o), last_loss) << stations << " stations";
    if (stations == 0) idle_latency = o.mean_latency_s;
    last_latency = o.mean_latency_s;
    last_loss = loss_of(o);
  }
  // Past saturation each message waits its turn among the stations: several times the idle
  // channel's latency (about 1 ms; 7 ms with six loaders).
  EXPECT_GT(last_latency, 4.0 * idle_latency);
}

TEST(Ns3Network, LossGrowsWithDistancePastTheRange) {
  // Without fading the range ends sharply (between 80 and 100 m at the defaults); with Rayleigh
  // fading loss grows with distance.
  EXPECT_LT(loss_of(exchange(ns3_params(), {{0, 0}, {80, 0}}, 300)), 0.05);
  EXPECT_EQ(loss_of(exchange(ns3_params(), {{0, 0}, {100, 0}}, 300)), 1.0);
  NetworkParams fading = ns3_params();
  fading.ns3.fading = Fading::rayleigh;
  double last = -1.0;
  for (const double d : {5.0, 40.0, 80.0, 150.0}) {
    const double loss = loss_of(exchange(fading, {{0, 0}, {d, 0}}, 300));
    EXPECT_GT(loss, last) << d << " m";
    last = loss;
    if (d == 5.0) {
      EXPECT_LT(loss, 0.05);
    }
  }
  EXPECT_GT(last, 0.95);
}

TEST(Ns3Network, TheSameSeedGivesTheSameFatesAndAnotherSeedOthers) {
  const std::vector<Vec2> at{{0, 0}, {2, 0}, {0, 2}};
  const Outcome a = exchange(ns3_params(), at, 150, 5), b = exchange(ns3_params(), at, 150, 5),
                c = exchange(ns3_params(), at, 150, 6);
  ASSERT_EQ(a.settled.size(), b.settled.size());
  bool other = false;
  for (std::size_t i = 0; i < a.settled.size(); ++i) {
    for (std::size_t j = 0; j < a.settled[i].deliveries.size(); ++j) {
      EXPECT_EQ(a.settled[i].deliveries[j].arrival_ns, b.settled[i].deliveries[j].arrival_ns);
      other |= a.settled[i].deliveries[j].arrival_ns != c.settled[i].deliveries[j].arrival_ns;
    }
  }
  EXPECT_TRUE(other);
}

TEST(Ns3Network, AnAccessPointRelaysTheBroadcastsOnceTheStationsHaveJoinedIt) {
  NetworkParams p = ns3_params();
  p.ns3.mode = WifiMode::access_point;
  p.ns3.access_point = {0.0, -4.0};
  const Outcome ap = exchange(p, {{-1, 0}, {1, 0}}, 300);
  const Outcome adhoc = exchange(ns3_params(), {{-1, 0}, {1, 0}}, 300);
  ASSERT_GT(ap.deliveries, 0u);
  // Two hops (up to the access point, acknowledged, and down again) take longer than one.
  EXPECT_GT(ap.mean_latency_s, adhoc.mean_latency_s);
  // Messages before association are lost; after, most arrive (6 % lost here: the relayed
  // broadcasts collide now and then).
  std::size_t late_lost = 0, late = 0;
  for (const SettledMessage& m : ap.settled) {
    if (m.sent_ns < 2000 * kNsPerMs) continue;
    for (const Delivery& d : m.deliveries) late_lost += !d.delivered, ++late;
  }
  EXPECT_LT(static_cast<double>(late_lost) / static_cast<double>(late), 0.12);
}

TEST(Ns3Network, TheWireSizeAndTheBackgroundStations) {
  TeammateMessage m;
  const std::size_t base = wire_bytes(m);
  m.opponents.resize(3);
  EXPECT_EQ(wire_bytes(m), base + 3 * 8);
  EXPECT_EQ(base, 16u + 24u + 9u + 89u + 2u);
  BackgroundParams b;
  b.stations = 4;
  b.distance = 2.0;
  FieldParams field;  // walls' corners at (5.5, 4)
  const auto at = background_positions(b, field);
  ASSERT_EQ(at.size(), 4u);
  for (const Vec2& q : at) EXPECT_NEAR(std::hypot(q.x, q.y), std::hypot(5.5, 4.0) + 2.0, 1e-12);
  EXPECT_NEAR(at[1].x, 0.0, 1e-12);
}

}  // namespace
}  // namespace wmsim
