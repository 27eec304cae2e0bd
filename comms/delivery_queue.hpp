#pragma once
// Payloads in flight, released in order of arrival time and, among equal arrival times, in the
// order they were pushed, so that a run's event order is fully determined. Each push is released
// exactly once, so a message reaches each receiver at most once.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "base/assert.hpp"
#include "comms/link_chain.hpp"
#include "comms/network.hpp"
#include "wmsim/types.hpp"

namespace wmsim {

template <class Payload>
class DeliveryQueue {
 public:
  struct Item {
    TimeNs arrival_ns = 0;
    RobotId receiver = 0;
    std::uint64_t seq = 0;  ///< push order, the tie-breaker
    Payload payload{};
  };

  void push(TimeNs arrival_ns, RobotId receiver, Payload payload) {
    heap_.push_back({arrival_ns, receiver, next_seq_++, std::move(payload)});
    std::push_heap(heap_.begin(), heap_.end(), later);
  }

  // Pushes one copy of `payload` for each delivered entry of a Network::send result.
  void push(const std::vector<Delivery>& deliveries, const Payload& payload) {
    for (const Delivery& d : deliveries) {
      if (d.delivered) push(d.arrival_ns, d.receiver, payload);
    }
  }

  // Moves the earliest item into `out` and returns true if it arrives at or before now_ns.
  bool pop_due(TimeNs now_ns, Item& out) {
    if (heap_.empty() || heap_.front().arrival_ns > now_ns) return false;
    std::pop_heap(heap_.begin(), heap_.end(), later);
    out = std::move(heap_.back());
    heap_.pop_back();
#if WMSIM_ASSERTS_ON
    WMSIM_ASSERT(out.arrival_ns >= last_popped_ns_, "DeliveryQueue: an item popped before an earlier one");
    last_popped_ns_ = out.arrival_ns;
#endif
    return true;
  }

  // Arrival time of the earliest item, kNeverNs when empty.
  TimeNs next_arrival() const { return heap_.empty() ? kNeverNs : heap_.front().arrival_ns; }
  std::size_t size() const { return heap_.size(); }
  bool empty() const { return heap_.empty(); }
  // Keeps the storage: pushes after it allocate only beyond the largest size reached so far.
  void clear() {
    heap_.clear();
#if WMSIM_ASSERTS_ON
    last_popped_ns_ = std::numeric_limits<TimeNs>::min();
#endif
  }
  void reserve(std::size_t n) { heap_.reserve(n); }

 private:
  // Heap order: the item that comes out first sits at the front.
  static bool later(const Item& a, const Item& b) {
    return a.arrival_ns != b.arrival_ns ? a.arrival_ns > b.arrival_ns : a.seq > b.seq;
  }

  std::vector<Item> heap_;
  std::uint64_t next_seq_ = 0;
#if WMSIM_ASSERTS_ON
  TimeNs last_popped_ns_ = std::numeric_limits<TimeNs>::min();  ///< for the order assertion
#endif
};

}  // namespace wmsim
