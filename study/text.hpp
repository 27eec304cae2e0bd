#pragma once
// The words and numbers the study's pages share (report.md and its sections): how a number, a
// key, a finding and a check are printed.

#include <string>

#include "study/report.hpp"

namespace wmsim {

// x by the printf format f; "–" when x is not finite.
std::string fmt(double x, const char* f = "%.4f");
// The key without its "estimators." prefix, for tables.
std::string short_key(const std::string& key);
// "7 (S vs SC)"; "(A vs B)" for a finding without a number.
std::string finding_label(const Finding& f);
// "ball position: SC higher than S", and the like.
std::string describe_check(const FindingCheck& c);

}  // namespace wmsim
