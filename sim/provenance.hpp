#pragma once
// The identity a run made now has (eval/provenance.hpp): this build's version and build id
// (sim/build_info.hpp), the identity of each plugin the run's scenario uses, as it was when
// loaded, and the SHA-256 of the scenario.yaml the run writes.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/params.hpp"
#include "eval/provenance.hpp"

namespace wmsim {

// SHA-256 of bytes, as 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);
// SHA-256 of a file's bytes; std::runtime_error naming the file when it cannot be read.
std::string sha256_file(const std::string& path);

// The code part of the identity of a run of `scenario` (its variant's plugin and its opponent
// tracker's, if either is a plugin's); scenario_sha256 left empty.
RunIdentity code_identity(const Scenario& scenario);
// The whole identity: code_identity with the SHA-256 of scenario_yaml, the scenario.yaml text.
RunIdentity run_identity(const Scenario& scenario, std::string_view scenario_yaml);

// Why a finished run of identity `stored` is not what this wmsim and the plugin files at their
// recorded paths would make now ("" if it is): another build, or a plugin file changed or gone.
// `hashes` caches each plugin file's SHA-256 by path.
std::string stale_code(const std::optional<RunIdentity>& stored, std::map<std::string, std::string>& hashes);

// "wmsim 0.1.0 (build 3fa2c1d9e0b1..., commit 1a2b3c4d5e6f, Release, GNU 12.2.0)": `wmsim --version`.
std::string version_text();

}  // namespace wmsim
