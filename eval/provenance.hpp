#pragma once
// A run's identity (README "What a folder guarantees"): the code that made it, recorded in the
// run's provenance.yaml beside its scenario.yaml. A finished run is current only when both are
// the ones a run would write now; pooling runs made by different code is refused.
//
// provenance.yaml:
//   wmsim:
//     version: 0.1.0                 # CMake's project(VERSION)
//     build_id: <64 hex digits>      # SHA-256 of every source file that can change a result
//   plugins:                         # the plugins the run used: its variant's, its opponent tracker's
//     - role: world_model            # world_model | opponent_tracker
//       name: EKF                    # the variant or tracker name
//       path: /abs/libball_ekf.so    # as loaded, made absolute
//       sha256: <64 hex digits>      # of the library file, or of a Python plugin's module file
//       interface_version: 3
//   inputs:                          # only when the run read data files besides its scenario
//     - role: network_trace          # network.model trace's file
//       path: /abs/venue.csv
//       sha256: <64 hex digits>
//   scenario_sha256: <64 hex digits> # of the run's scenario.yaml
//
// The file names no time, host or commit: a run stays a pure function of its scenario and its code.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace wmsim {

struct PluginIdentity {
  std::string role;  ///< "world_model" or "opponent_tracker"
  std::string name;  ///< the variant or tracker it provides to the run
  std::string path;  ///< the file as loaded (absolute)
  std::string sha256;
  int interface_version = 0;
  bool operator==(const PluginIdentity&) const = default;
};

// A data file a run read besides its scenario (a network trace): its content is part of what the
// run is, so a changed file makes the run stale like a changed plugin.
struct InputIdentity {
  std::string role;  ///< "network_trace"
  std::string path;  ///< absolute, as the scenario names it
  std::string sha256;
  bool operator==(const InputIdentity&) const = default;
};

struct RunIdentity {
  std::string version;
  std::string build_id;
  std::vector<PluginIdentity> plugins;
  std::vector<InputIdentity> inputs;  ///< written only when there are any
  std::string scenario_sha256;

  // The code part, on one line without commas (a CSV cell): "wmsim 0.1.0 build 3fa2c1d9e0b1"
  // and, per plugin, "; plugin libx.so sha256 ab12cd34ef56" (for an opponent tracker "; opponent
  // tracker NAME of plugin libx.so sha256 ..."), and per input "; network_trace venue.csv sha256 ...".
  std::string code_label() const;
  bool operator==(const RunIdentity&) const = default;
};

std::string provenance_yaml(const RunIdentity& identity);
// The run's provenance.yaml; nullopt when the folder has none (a run made before wmsim recorded
// it). A malformed file is an InputError naming it, its line and column.
std::optional<RunIdentity> read_provenance(const std::string& run_dir);

// Why a run of identity `stored` (nullopt: unknown) was not made by the code of `now`: "" when
// the same (the scenario aside: scenario.yaml itself is compared), else e.g. "made by another
// build (3fa2c1d9e0b1, now 77be01aa2c3d)" or "made with another plugin libx.so (sha256 ab12..., now
// cd34...)".
std::string code_difference(const std::optional<RunIdentity>& stored, const RunIdentity& now);

// Pooling runs made by different code (another build, or for one variant another plugin file)
// was refused: the message names two such runs and how they differ. The command line exits 1.
class MixedProvenance : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wmsim
