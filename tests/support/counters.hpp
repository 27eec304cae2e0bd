#pragma once
// The counts a world model or a component reports (wmsim/types.hpp, Counter), as a list.

#include "wmsim/types.hpp"

namespace wmsim::test_support {

template <class T>
Counters counters_of(const T& counted) {
  Counters c;
  counted.add_counters(c);
  return c;
}

}  // namespace wmsim::test_support
