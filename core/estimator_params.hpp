#pragma once
// Parameters of each robot's world model (SPEC §4, §5).

#include <string>

#include "core/reflect.hpp"

namespace wmsim {

struct EstimatorParams {
  std::string variant = "T";  ///< the thesis variant whose components the world model uses (SPEC §5)

  template <class V> void visit(V& v) {
    v("variant", variant, "world-model variant (SPEC §5)",
      Choices{"O", "P", "Q", "R", "RB", "S", "SB", "SC", "SD", "T"});
  }
};

}  // namespace wmsim
