#include "study/text.hpp"

#include <cmath>
#include <cstdio>

namespace wmsim {

std::string fmt(double x, const char* f) {
  if (!std::isfinite(x)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string short_key(const std::string& key) {
  const std::string prefix = "estimators.";
  return key.rfind(prefix, 0) == 0 ? key.substr(prefix.size()) : key;
}

std::string finding_label(const Finding& f) {
  return (f.number ? std::to_string(f.number) + " (" : std::string("(")) + f.a + " vs " + f.b + ")";
}

std::string describe_check(const FindingCheck& c) {
  const std::string s =
      std::string(target_kind_name(c.statistic.kind)) + " " + std::string(quantity_name(c.statistic.quantity));
  switch (c.expect) {
    case Expectation::lower:
      return s + ": " + c.b + " lower than " + c.a;
    case Expectation::higher:
      return s + ": " + c.b + " higher than " + c.a;
    case Expectation::similar:
      return s + ": " + c.b + " close to " + c.a;
    case Expectation::gain_shrinks:
      return s + ": gain of " + c.b + " over " + c.a + " smaller than on " + c.reference_network;
  }
  return s;
}

}  // namespace wmsim
