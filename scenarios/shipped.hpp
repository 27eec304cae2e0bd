#pragma once
// The files shipped in scenarios/, built into the program: every scenario (scenarios/NAME.yaml)
// and every benchmark suite (scenarios/suites/NAME.yaml), by name (the file name without .yaml),
// in name order: the repository's files at build time. A run records its scenario.yaml, so a run
// of a changed world is stale; a scorecard names the SHA-256 of its suite's text.

#include <optional>
#include <span>
#include <string_view>

namespace wmsim {

struct ShippedFile {
  std::string_view name;  ///< the file name without .yaml
  std::string_view text;
};

std::span<const ShippedFile> shipped_scenarios();
std::span<const ShippedFile> shipped_suites();
// The file of that name, if one is shipped.
inline std::optional<std::string_view> shipped_text(std::span<const ShippedFile> files, std::string_view name) {
  for (const ShippedFile& f : files)
    if (f.name == name) return f.text;
  return std::nullopt;
}

}  // namespace wmsim
