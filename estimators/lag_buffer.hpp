#pragma once
// The out-of-sequence measurement history of docs/thesis.md §4.3 (STYLE lesson 7), generic over a filter's
// copyable State and its Measurement: an ordered history of (timestamp, measurement, state after
// it). A late measurement is inserted at its place and every stored measurement after it is
// replayed from the state before it; one older than anything the history can rebuild is dropped
// and counted.
//
// The history holds at most max_count entries, none more than max_age behind the newest. The
// state after the last evicted entry is kept as the base, so a measurement is accepted when it is
// no older than that entry. Storage is a ring of max_count + 1 slots created once; entries move
// by swapping and states are copy-assigned into existing ones, so a filter whose State keeps its
// capacity (std::vector particles) runs allocation-free once every slot has been used.

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "base/assert.hpp"

#include "model/estimator_params.hpp"
#include "wmsim/types.hpp"

namespace wmsim {

template <class State, class Measurement>
class LagBuffer {
 public:
  struct Entry {
    TimeNs t = 0;
    Measurement measurement{};
    State state{};
  };
  enum class Outcome { appended, inserted, merged, dropped };
  struct Stats {
    std::uint64_t accepted = 0;  ///< measurements taken in (appended, inserted or merged)
    std::uint64_t late = 0;      ///< of those, inserted before or merged into a stored entry
    std::uint64_t dropped = 0;   ///< too old for the history
    std::uint64_t replayed = 0;  ///< stored measurements re-applied after a late one
  };

  LagBuffer(const HistoryParams& p, State initial)
      : max_count_(static_cast<std::size_t>(std::max(1, p.max_count))),
        max_age_ns_(seconds_to_ns(p.max_age)),
        slots_(max_count_ + 1, Entry{0, Measurement{}, initial}),
        base_(std::move(initial)) {}

  // Takes a measurement stamped t. apply(State&, const Measurement&, TimeNs t) advances a state
  // to t and updates it with the measurement.
  template <class Apply>
  Outcome insert(TimeNs t, const Measurement& m, Apply&& apply) {
    if (t < base_t_) {
      ++stats_.dropped;
      return Outcome::dropped;
    }
    // Later than every stored entry with the same stamp, so equal stamps keep their arrival order.
    std::size_t pos = size_;
    while (pos > 0 && slot(pos - 1).t > t) --pos;
    const bool late = pos < size_;
    ++size_;
    for (std::size_t k = size_ - 1; k > pos; --k) std::swap(slot(k), slot(k - 1));
    Entry& e = slot(pos);
    e.t = t;
    e.measurement = m;
    WMSIM_ASSERT((pos == 0 || slot(pos - 1).t <= t) && (pos + 1 == size_ || t < slot(pos + 1).t),
                 "LagBuffer: a measurement out of time order");
    recompute_from(pos, apply);
    ++stats_.accepted;
    if (late) ++stats_.late;
    evict();
    return late ? Outcome::inserted : Outcome::appended;
  }

  // As insert, except that a measurement with the same stamp as a stored entry is merged into it
  // (merge(Measurement& stored, const Measurement& m)) and the history recomputed from there.
  template <class Merge, class Apply>
  Outcome insert_or_merge(TimeNs t, const Measurement& m, Merge&& merge, Apply&& apply) {
    for (std::size_t k = size_; k > 0; --k) {
      Entry& e = slot(k - 1);
      if (e.t < t) break;
      if (e.t == t) {
        merge(e.measurement, m);
        recompute_from(k - 1, apply);
        ++stats_.accepted;
        ++stats_.late;
        return Outcome::merged;
      }
    }
    return insert(t, m, std::forward<Apply>(apply));
  }

  // The state after the newest measurement (the initial state while there is none).
  const State& latest() const { return size_ ? slot(size_ - 1).state : base_; }
  std::size_t size() const { return size_; }
  // Entry i counted from the oldest.
  const Entry& entry(std::size_t i) const { return slot(i); }
  // The oldest stamp a measurement may carry and still be used.
  TimeNs earliest_accepted() const { return base_t_; }
  const Stats& stats() const { return stats_; }

  // Forgets the history and starts again from `initial`.
  void reset(const State& initial) {
    base_ = initial;
    base_t_ = kEarliest;
    size_ = 0;
  }

 private:
  static constexpr TimeNs kEarliest = -(TimeNs{1} << 62);

  Entry& slot(std::size_t k) {
    WMSIM_ASSERT(k < slots_.size(), "LagBuffer: slot beyond the ring");
    return slots_[(head_ + k) % slots_.size()];
  }
  const Entry& slot(std::size_t k) const {
    WMSIM_ASSERT(k < slots_.size(), "LagBuffer: slot beyond the ring");
    return slots_[(head_ + k) % slots_.size()];
  }

  template <class Apply>
  void recompute_from(std::size_t pos, Apply& apply) {
    for (std::size_t k = pos; k < size_; ++k) {
      Entry& e = slot(k);
      e.state = k == 0 ? base_ : slot(k - 1).state;
      apply(e.state, static_cast<const Measurement&>(e.measurement), e.t);
      if (k > pos) ++stats_.replayed;
    }
  }

  void evict() {
    while (size_ > max_count_ || (size_ > 1 && slot(size_ - 1).t - slot(0).t > max_age_ns_)) {
      Entry& e = slot(0);
      std::swap(base_, e.state);
      base_t_ = e.t;
      head_ = (head_ + 1) % slots_.size();
      --size_;
    }
  }

  std::size_t max_count_;
  TimeNs max_age_ns_;
  std::vector<Entry> slots_;
  State base_;
  TimeNs base_t_ = kEarliest;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  Stats stats_;
};

}  // namespace wmsim
