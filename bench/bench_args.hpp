#pragma once
// Command-line helpers the benchmark programs share.

#include <string>
#include <vector>

namespace wmsim::bench {

// The comma-separated list `text` ("T,U"), or `fallback` when text is null.
inline std::vector<std::string> comma_list(const char* text, std::vector<std::string> fallback) {
  if (!text) return fallback;
  std::vector<std::string> out;
  const std::string list = text;
  for (std::size_t a = 0, c; a <= list.size(); a = c + 1) {
    c = list.find(',', a);
    if (c == std::string::npos) c = list.size();
    out.push_back(list.substr(a, c - a));
  }
  return out;
}

}  // namespace wmsim::bench
