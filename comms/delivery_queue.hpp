#pragma once
// Payloads in flight, released in order of arrival time and, among equal arrival times, in the
// order they were pushed, so that a run's event order is fully determined. Each push is released
// exactly once, so a message reaches each receiver at most once. A broadcast's payload is stored
// once for all its receivers; the heap holds small entries that point at it.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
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
  // A delivery as pop_due hands it out, with its own payload.
  struct Item {
    TimeNs arrival_ns = 0;
    RobotId receiver = 0;
    std::uint64_t seq = 0;  ///< push order, the tie-breaker
    Payload payload{};
  };
  // A delivery as pop_due_shared hands it out: the payload stays in the queue, one copy for every
  // receiver of a broadcast, readable with payload() until the delivery is released.
  struct Arrival {
    TimeNs arrival_ns = 0;
    RobotId receiver = 0;
    std::uint64_t seq = 0;
    std::uint32_t slot = 0;  ///< where its payload is stored
  };

  void push(TimeNs arrival_ns, RobotId receiver, Payload payload) {
    const std::uint32_t slot = store(std::move(payload), 1);
    push_entry(arrival_ns, receiver, slot);
  }

  // Pushes one delivery for each delivered entry of a Network::send result; the payload is
  // stored once for all of them.
  void push(const std::vector<Delivery>& deliveries, const Payload& payload) {
    std::uint32_t receivers = 0;
    for (const Delivery& d : deliveries) receivers += d.delivered ? 1u : 0u;
    if (receivers == 0) return;
    const std::uint32_t slot = store(payload, receivers);
    for (const Delivery& d : deliveries) {
      if (d.delivered) push_entry(d.arrival_ns, d.receiver, slot);
    }
  }

  // Moves the earliest delivery into `out` (its payload copied, or moved when no other delivery
  // shares it) and returns true if it arrives at or before now_ns.
  bool pop_due(TimeNs now_ns, Item& out) {
    Arrival a;
    if (!pop_due_shared(now_ns, a)) return false;
    out.arrival_ns = a.arrival_ns;
    out.receiver = a.receiver;
    out.seq = a.seq;
    Stored& st = stored_[a.slot];
    if constexpr (std::is_copy_assignable_v<Payload>) {
      if (st.deliveries == 1) {
        out.payload = std::move(st.payload);
      } else {
        out.payload = st.payload;
      }
    } else {
      // A move-only payload is pushed one receiver at a time: no other delivery shares it.
      out.payload = std::move(st.payload);
    }
    release(a);
    return true;
  }

  // The earliest delivery, if it arrives at or before now_ns, leaving its payload stored: read it
  // with payload(out) and give it back with release(out). A delivery's payload stays where it is
  // until released, whatever else is popped; a push may move the stored payloads, so read what you
  // popped before the next push.
  bool pop_due_shared(TimeNs now_ns, Arrival& out) {
    if (heap_.empty() || heap_.front().arrival_ns > now_ns) return false;
    std::pop_heap(heap_.begin(), heap_.end(), later);
    out = heap_.back();
    heap_.pop_back();
#if WMSIM_ASSERTS_ON
    WMSIM_ASSERT(out.arrival_ns >= last_popped_ns_, "DeliveryQueue: an item popped before an earlier one");
    last_popped_ns_ = out.arrival_ns;
#endif
    return true;
  }
  const Payload& payload(const Arrival& a) const { return stored_[a.slot].payload; }
  // Once every delivery of a payload is released its storage is reused (its capacity kept).
  void release(const Arrival& a) {
    Stored& st = stored_[a.slot];
    WMSIM_ASSERT(st.deliveries > 0, "DeliveryQueue: a delivery released twice");
    if (--st.deliveries == 0) free_.push_back(a.slot);
  }

  // Arrival time of the earliest item, kNeverNs when empty.
  TimeNs next_arrival() const { return heap_.empty() ? kNeverNs : heap_.front().arrival_ns; }
  std::size_t size() const { return heap_.size(); }
  // Payloads held for deliveries not yet released (a broadcast's counts once).
  std::size_t stored_payloads() const { return stored_.size() - free_.size(); }
  bool empty() const { return heap_.empty(); }
  // Keeps the storage: pushes after it allocate only beyond the largest size reached so far.
  void clear() {
    heap_.clear();
    free_.clear();
    for (std::uint32_t i = 0; i < stored_.size(); ++i) {
      stored_[i].deliveries = 0;
      free_.push_back(i);
    }
#if WMSIM_ASSERTS_ON
    last_popped_ns_ = std::numeric_limits<TimeNs>::min();
#endif
  }
  void reserve(std::size_t n) {
    heap_.reserve(n);
    stored_.reserve(n);
    free_.reserve(n);
  }

 private:
  struct Stored {
    Payload payload{};
    std::uint32_t deliveries = 0;  ///< not yet released
  };

  // A slot for a payload awaited by `deliveries` deliveries: a free one (assigned into, keeping
  // its storage) or a new one.
  template <class P>
  std::uint32_t store(P&& payload, std::uint32_t deliveries) {
    std::uint32_t slot;
    if (!free_.empty()) {
      slot = free_.back();
      free_.pop_back();
      stored_[slot].payload = std::forward<P>(payload);
    } else {
      WMSIM_ASSERT(stored_.size() < std::numeric_limits<std::uint32_t>::max(), "DeliveryQueue: too many payloads");
      slot = static_cast<std::uint32_t>(stored_.size());
      stored_.push_back({std::forward<P>(payload), 0});
    }
    stored_[slot].deliveries = deliveries;
    return slot;
  }
  void push_entry(TimeNs arrival_ns, RobotId receiver, std::uint32_t slot) {
    heap_.push_back({arrival_ns, receiver, next_seq_++, slot});
    std::push_heap(heap_.begin(), heap_.end(), later);
  }
  // Heap order: the item that comes out first sits at the front.
  static bool later(const Arrival& a, const Arrival& b) {
    return a.arrival_ns != b.arrival_ns ? a.arrival_ns > b.arrival_ns : a.seq > b.seq;
  }

  std::vector<Arrival> heap_;
  std::vector<Stored> stored_;
  std::vector<std::uint32_t> free_;
  std::uint64_t next_seq_ = 0;
#if WMSIM_ASSERTS_ON
  TimeNs last_popped_ns_ = std::numeric_limits<TimeNs>::min();  ///< for the order assertion
#endif
};

}  // namespace wmsim
