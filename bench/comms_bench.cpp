// Cost of the network model on the hot path of a run: one broadcast, and one message through the
// delivery queue.

#include <benchmark/benchmark.h>

#include <vector>

#include "comms/delivery_queue.hpp"
#include "comms/network.hpp"
#include "wmsim/types.hpp"

namespace wmsim {
namespace {

void BM_NetworkSend(benchmark::State& state) {
  NetworkParams p;
  p.condition = NetworkCondition::medium;
  p.links = state.range(1) ? LinkSharing::per_link : LinkSharing::shared;
  const int n_robots = static_cast<int>(state.range(0));
  Network net(p, n_robots, 1);
  std::vector<Delivery> out;
  out.reserve(static_cast<std::size_t>(n_robots));
  TimeNs t_ns = 0;
  int sender = 0;
  for (auto _ : state) {
    net.send(sender, t_ns, out);
    benchmark::DoNotOptimize(out.data());
    sender = (sender + 1) % n_robots;
    t_ns += 10 * kNsPerMs;
  }
  state.SetItemsProcessed(state.iterations() * (n_robots - 1));
}
BENCHMARK(BM_NetworkSend)->Args({3, 0})->Args({3, 1})->Args({16, 1});

// Steady state of a 3-robot team broadcasting every 30 ms in the bad network: push one broadcast,
// release what is due.
void BM_QueueBroadcastAndRelease(benchmark::State& state) {
  NetworkParams p;
  p.condition = NetworkCondition::bad;
  Network net(p, 3, 1);
  DeliveryQueue<TeammateMessage> q;
  q.reserve(1024);
  std::vector<Delivery> out;
  out.reserve(3);
  DeliveryQueue<TeammateMessage>::Item item;
  TimeNs t_ns = 0;
  int sender = 0;
  for (auto _ : state) {
    net.send(sender, t_ns, out);
    q.push(out, TeammateMessage{sender, t_ns, {}, {}, false, {}, {}, {}});
    while (q.pop_due(t_ns, item)) benchmark::DoNotOptimize(item.payload.stamp);
    sender = (sender + 1) % 3;
    t_ns += 10 * kNsPerMs;
  }
}
BENCHMARK(BM_QueueBroadcastAndRelease);

}  // namespace
}  // namespace wmsim
