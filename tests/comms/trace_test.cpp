#include "comms/trace.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "base/errors.hpp"
#include "comms/network.hpp"
#include "tests/support/files.hpp"

namespace wmsim {
namespace {

NetworkTrace parse(const std::string& text, TraceUnit unit = TraceUnit::s) {
  return parse_network_trace(text, "t.csv", unit);
}

std::string refusal(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(NetworkTrace, ReadsTheDocumentedColumnsInAnyOrder) {
  const NetworkTrace t = parse("link,latency,send_time\na->b,0.031,0.5\nb->a,lost,0.5\na->b,,0.53\n");
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_DOUBLE_EQ(t.latency_s[0], 0.031);
  EXPECT_TRUE(std::isnan(t.latency_s[1]));
  EXPECT_TRUE(std::isnan(t.latency_s[2]));
  EXPECT_EQ(t.send_s, (std::vector<double>{0.5, 0.5, 0.53}));
  EXPECT_EQ(t.link, (std::vector<std::string>{"a->b", "b->a", "a->b"}));
  EXPECT_EQ(t.line, (std::vector<std::size_t>{2, 3, 4}));
}

TEST(NetworkTrace, ReadsAOneColumnFileOfMillisecondsWithoutHeaderAsToolsWriteThem) {
  // CRLF ends, a blank line, spaces and no end on the last line.
  const NetworkTrace t = parse("25.5\r\n\r\n 40 \r\nlost\r\n12", TraceUnit::ms);
  ASSERT_EQ(t.rows(), 4u);
  EXPECT_DOUBLE_EQ(t.latency_s[0], 0.0255);
  EXPECT_DOUBLE_EQ(t.latency_s[1], 0.040);
  EXPECT_TRUE(std::isnan(t.latency_s[2]));
  EXPECT_DOUBLE_EQ(t.latency_s[3], 0.012);
  EXPECT_FALSE(t.timed());
  EXPECT_FALSE(t.has_links());
  EXPECT_EQ(t.line, (std::vector<std::size_t>{1, 3, 4, 5}));
}

TEST(NetworkTrace, ReadsARunsMessagesAsATraceOfItsLinks) {
  const NetworkTrace t = parse(
      "sent_t,sender,receiver,network_state,delivered,latency\n0.000000,alpha,beta,good,1,0.031000\n"
      "0.000000,alpha,gamma,bad,0,\n0.030000,beta,alpha,good,1,0.029000\n");
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.link, (std::vector<std::string>{"alpha->beta", "alpha->gamma", "beta->alpha"}));
  EXPECT_EQ(t.send_s, (std::vector<double>{0.0, 0.0, 0.03}));
  EXPECT_DOUBLE_EQ(t.latency_s[0], 0.031);
  EXPECT_TRUE(std::isnan(t.latency_s[1]));
  EXPECT_EQ(refusal("sent_t,sender,receiver,network_state,delivered,latency\n0,a,b,good,2,0.1\n"),
            "t.csv:2:12: delivered '2' is not 0 or 1");
}

TEST(NetworkTrace, RefusesBadFilesNamingLineAndColumn) {
  EXPECT_EQ(refusal(""), "t.csv: no rows (expected a header such as latency,send_time,link and a row per message)");
  EXPECT_EQ(refusal("latency\n"), "t.csv: no rows after the header; a trace needs one row per message");
  EXPECT_EQ(refusal("latency,size\n0.1,3\n"), "t.csv:1:9: unknown column 'size'; allowed: latency, send_time, link");
  EXPECT_EQ(refusal("send_time,link\n1,a->b\n"),
            "t.csv:1:1: no latency column; the header must name latency (and optionally send_time, link)");
  EXPECT_EQ(refusal("latency,latency\n1,2\n"), "t.csv:1:9: column 'latency' appears twice");
  EXPECT_EQ(refusal("latency\n0.02\n-0.01\n"), "t.csv:3:1: latency -0.01 is negative; allowed: >= 0");
  EXPECT_EQ(refusal("latency\nfast\n"),
            "t.csv:2:1: latency 'fast' is not a number; allowed: a latency >= 0, or an empty cell or lost for a lost "
            "message");
  EXPECT_EQ(refusal("latency\ninf\n").substr(0, 31), "t.csv:2:1: latency 'inf' is not");
  EXPECT_EQ(refusal("send_time,latency\n0.2,0.01\n0.1,0.01\n"),
            "t.csv:3:1: send_time 0.1 is before the previous row's; the rows must be in the order they were sent");
  EXPECT_EQ(refusal("send_time,latency\n-1,0.01\n"), "t.csv:2:1: send_time -1 is negative; allowed: >= 0");
  EXPECT_EQ(refusal("latency,link\n0.01,alpha\n"),
            "t.csv:2:6: link 'alpha' is not SENDER->RECEIVER (two robot names of the team)");
  EXPECT_EQ(refusal("latency,send_time\n0.01,1,7\n"), "t.csv:2:8: row has 3 cells, expected 2 (one per header column)");
  EXPECT_EQ(refusal("latency,send_time\n0.01\n"), "t.csv:2:1: row has 1 cells, expected 2 (one per header column)");
  EXPECT_EQ(refusal(std::string("latency\n0.1\n\0", 14)), "t.csv: not a CSV file (binary data)");
}

TEST(NetworkTrace, ReadsAFileThroughTheBoundedReader) {
  const auto dir = test_support::fresh_test_dir("comms/trace_file");
  std::ofstream(dir / "a.csv") << "latency\n0.03\n";
  EXPECT_EQ(read_network_trace((dir / "a.csv").string(), TraceUnit::s).rows(), 1u);
  EXPECT_THROW(read_network_trace((dir / "none.csv").string(), TraceUnit::s), InputError);
  EXPECT_THROW(read_network_trace(dir.string(), TraceUnit::s), InputError);  // a folder
}

// --- the network replaying a trace ------------------------------------------------------------

struct TraceWorld {
  std::filesystem::path file;
  NetworkParams params;
};

TraceWorld trace_world(const std::string& name, const std::string& text, LinkSharing links = LinkSharing::shared) {
  const auto dir = test_support::fresh_test_dir("comms/trace_" + name);
  TraceWorld w;
  w.file = dir / "trace.csv";
  std::ofstream(w.file) << text;
  w.params.model = NetworkModel::trace;
  w.params.trace.file = w.file.string();
  w.params.links = links;
  return w;
}

const std::vector<std::string> kTeam{"alpha", "beta", "gamma"};
constexpr TimeNs kPeriod = 30 * kNsPerMs;

// Every delivery of `periods` broadcasts of every robot.
std::vector<Delivery> replay(Network& net, int periods) {
  std::vector<Delivery> all, out;
  for (int k = 0; k < periods; ++k) {
    for (RobotId s = 0; s < net.n_robots(); ++s) {
      net.send(s, k * kPeriod, out);
      all.insert(all.end(), out.begin(), out.end());
    }
  }
  return all;
}

TEST(NetworkTraceReplay, EveryMessageTakesARowOfTheTraceAndNothingArrivesBeforeItIsSent) {
  const TraceWorld w = trace_world("rows", "latency\n0.010\n0.020\nlost\n0.040\n0.050\n", LinkSharing::per_link);
  Network net(w.params, kTeam, 7);
  std::vector<Delivery> out;
  int lost = 0, n = 0;
  for (int k = 0; k < 100; ++k) {
    for (RobotId s = 0; s < 3; ++s) {
      const TimeNs t = k * kPeriod;
      net.send(s, t, out);
      ASSERT_EQ(out.size(), 2u);
      for (const Delivery& d : out) {
        ++n;
        EXPECT_EQ(d.state, LinkState::trace);
        if (!d.delivered) {
          ++lost;
          EXPECT_EQ(d.arrival_ns, kNeverNs);
          continue;
        }
        const TimeNs lat = d.arrival_ns - t;
        EXPECT_GE(lat, 0);
        EXPECT_TRUE(lat == 10 * kNsPerMs || lat == 20 * kNsPerMs || lat == 40 * kNsPerMs || lat == 50 * kNsPerMs)
            << lat;
      }
    }
  }
  // Each link loops over the five rows: one in five lost exactly (100 messages a link).
  EXPECT_EQ(lost * 5, n);
}

TEST(NetworkTraceReplay, EachLinkStartsAtItsOwnOffsetAndLoopsInOrder) {
  const TraceWorld w =
      trace_world("offsets", "latency\n0.001\n0.002\n0.003\n0.004\n0.005\n0.006\n0.007\n", LinkSharing::per_link);
  Network net(w.params, kTeam, 11);
  std::vector<Delivery> out;
  std::vector<std::vector<TimeNs>> per_link(6);
  for (int k = 0; k < 14; ++k) {
    for (RobotId s = 0; s < 3; ++s) {
      net.send(s, k * kPeriod, out);
      for (std::size_t j = 0; j < out.size(); ++j) per_link[s * 2 + j].push_back(out[j].arrival_ns - k * kPeriod);
    }
  }
  std::vector<TimeNs> starts;
  for (const auto& lat : per_link) {
    // Consecutive messages read consecutive rows, wrapping from the last to the first.
    for (std::size_t i = 1; i < lat.size(); ++i) {
      const TimeNs expect = lat[i - 1] == 7 * kNsPerMs ? kNsPerMs : lat[i - 1] + kNsPerMs;
      EXPECT_EQ(lat[i], expect);
    }
    starts.push_back(lat[0]);
  }
  // Six links on seven offsets: at least two different starts (all equal has chance 7^-5).
  std::sort(starts.begin(), starts.end());
  EXPECT_GT(std::unique(starts.begin(), starts.end()) - starts.begin(), 1);
}

TEST(NetworkTraceReplay, TheSharedChannelGivesEveryReceiverOfABroadcastTheSameRow) {
  const TraceWorld w = trace_world("shared", "latency\n0.011\nlost\n0.013\n0.014\n");
  Network net(w.params, kTeam, 3);
  std::vector<Delivery> out;
  for (int k = 0; k < 20; ++k) {
    net.send(k % 3, k * kPeriod, out);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].delivered, out[1].delivered);
    EXPECT_EQ(out[0].arrival_ns, out[1].arrival_ns);
  }
}

TEST(NetworkTraceReplay, ATimedTraceIsReadAtTheSendTimeSoBurstsKeepTheirDuration) {
  // 1 s of good messages every 10 ms, then 1 s lost: the trace's rows repeat every 2 s.
  std::string text = "send_time,latency\n";
  for (int i = 0; i < 200; ++i) text += std::to_string(i * 0.01) + "," + (i < 100 ? "0.005" : "lost") + "\n";
  const TraceWorld w = trace_world("timed", text, LinkSharing::per_link);
  // Sent every 30 ms for 20 s: on each link the losses come in runs of about 1 s (33 or 34
  // messages), the deliveries likewise, half of the time each.
  std::vector<Delivery> out;
  for (RobotId s = 0; s < 3; ++s) {
    Network n2(w.params, kTeam, 5);
    std::vector<int> runs;
    int run = 0;
    bool last = true;
    int lost = 0, total = 0;
    for (int k = 0; k < 667; ++k) {
      n2.send(s, k * kPeriod, out);
      const bool d = out[0].delivered;
      lost += !d;
      ++total;
      if (k > 0 && d != last) {
        runs.push_back(run);
        run = 0;
      }
      ++run;
      last = d;
    }
    ASSERT_GE(runs.size(), 15u);  // about 20 s of 1 s runs
    // Whole runs only (not the first and the last).
    for (std::size_t i = 1; i < runs.size(); ++i) {
      EXPECT_GE(runs[i], 33);
      EXPECT_LE(runs[i], 34);
    }
    EXPECT_NEAR(static_cast<double>(lost) / total, 0.5, 0.03);
  }
}

TEST(NetworkTraceReplay, TheSameSeedGivesTheSameDeliveriesAndAnotherSeedOthers) {
  const TraceWorld w =
      trace_world("seed", "latency\n0.01\n0.02\n0.03\nlost\n0.05\n0.06\n0.07\n0.08\n0.09\n", LinkSharing::per_link);
  Network a(w.params, kTeam, 42), b(w.params, kTeam, 42), c(w.params, kTeam, 43);
  const auto da = replay(a, 50), db = replay(b, 50), dc = replay(c, 50);
  ASSERT_EQ(da.size(), db.size());
  bool other = false;
  for (std::size_t i = 0; i < da.size(); ++i) {
    EXPECT_EQ(da[i].arrival_ns, db[i].arrival_ns);
    EXPECT_EQ(da[i].delivered, db[i].delivered);
    other |= da[i].arrival_ns != dc[i].arrival_ns;
  }
  EXPECT_TRUE(other);
}

TEST(NetworkTraceReplay, ALinkColumnGivesEachLinkItsOwnRows) {
  std::string text = "link,latency\n";
  int k = 1;
  for (const char* s : {"alpha", "beta", "gamma"}) {
    for (const char* r : {"alpha", "beta", "gamma"}) {
      if (std::string(s) == r) continue;
      // Link k's latencies are k ms and k ms + 0.1 ms.
      text += std::string(s) + "->" + r + "," + std::to_string(k * 1e-3) + "\n";
      text += std::string(s) + "->" + r + "," + std::to_string(k * 1e-3 + 1e-4) + "\n";
      ++k;
    }
  }
  const TraceWorld w = trace_world("links", text, LinkSharing::per_link);
  Network net(w.params, kTeam, 9);
  std::vector<Delivery> out;
  for (int p = 0; p < 4; ++p) {
    for (RobotId s = 0; s < 3; ++s) {
      net.send(s, p * kPeriod, out);
      for (std::size_t j = 0; j < 2; ++j) {
        const TimeNs lat = out[j].arrival_ns - p * kPeriod;
        const TimeNs base = static_cast<TimeNs>(s * 2 + j + 1) * kNsPerMs;
        EXPECT_TRUE(lat == base || lat == base + kNsPerMs / 10) << s << "->" << out[j].receiver << " " << lat;
      }
    }
  }
}

std::string network_refusal(const NetworkParams& p) {
  try {
    Network net(p, kTeam, 1);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(NetworkTraceReplay, RefusesATraceThatCannotServeTheTeam) {
  TraceWorld w = trace_world("refusals", "link,latency\nalpha->beta,0.01\n");
  EXPECT_EQ(network_refusal(w.params).substr(0, 63), "network.links: shared replays one channel for every link, but t");
  w.params.links = LinkSharing::per_link;
  EXPECT_EQ(network_refusal(w.params), w.file.string() +
                                           ": no rows for link alpha->gamma; a trace with a link column needs rows for "
                                           "every link of the team");
  std::ofstream(w.file) << "link,latency\nalpha->omega,0.01\n";
  EXPECT_EQ(network_refusal(w.params),
            w.file.string() + ":2: link 'alpha->omega' is not a link of the team (robots alpha, beta, gamma)");
  std::ofstream(w.file) << "link,latency\nbeta->beta,0.01\n";
  EXPECT_EQ(network_refusal(w.params),
            w.file.string() + ":2: link 'beta->beta' is not a link of the team (a robot to itself)");
  std::ofstream(w.file) << "send_time,latency\n1,0.01\n1,0.02\n";
  EXPECT_EQ(network_refusal(w.params).substr(w.file.string().size()),
            ": the send times of link alpha->beta span no time; give distinct send times, or leave out the send_time "
            "column");
  w.params.trace.file.clear();
  EXPECT_EQ(network_refusal(w.params),
            "network.trace.file: is empty; network.model trace replays the measured messages of a CSV file");
}

TEST(NetworkTraceReplay, TheThesisModelIsUntouchedByTheTraceKeys) {
  // A trace file named but model hidden_markov: the chain's deliveries, as without it.
  NetworkParams plain;
  NetworkParams named = plain;
  named.trace.file = "/nonexistent/trace.csv";
  Network a(plain, kTeam, 4), b(named, kTeam, 4);
  EXPECT_EQ(a.trace(), nullptr);
  const auto da = replay(a, 30), db = replay(b, 30);
  for (std::size_t i = 0; i < da.size(); ++i) {
    EXPECT_EQ(da[i].arrival_ns, db[i].arrival_ns);
    EXPECT_NE(da[i].state, LinkState::trace);
  }
}

}  // namespace
}  // namespace wmsim
