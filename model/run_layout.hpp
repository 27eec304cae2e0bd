#pragma once
// The files of a run folder (README "Outputs of a run"): their names and CSV columns, in one
// place for the run loop that writes them, the renderer that reads them and the run folder that
// replaces them.

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace wmsim::run_layout {

inline constexpr std::string_view kScenario = "scenario.yaml";
inline constexpr std::string_view kProvenance =
    "provenance.yaml";                                        ///< the code that made the run (eval/provenance.hpp)
inline constexpr std::string_view kSummary = "summary.csv";   ///< written last: marks a finished run
inline constexpr std::string_view kErrorsBin = "errors.bin";  ///< every sample (record level errors and above)
inline constexpr std::string_view kErrorsSketch = "errors.sketch";  ///< the samples' quantile sketches (every level)
inline constexpr std::string_view kConsistency =
    "consistency.csv";                                       ///< NEES sums of the reported covariances (every level)
inline constexpr std::string_view kNeesSeries = "nees.csv";  ///< NEES once a second, per track (every level)
inline constexpr std::string_view kTruth = "truth.csv";
inline constexpr std::string_view kEstimates = "estimates.csv";
inline constexpr std::string_view kErrors = "errors.csv";
inline constexpr std::string_view kSensors = "sensors.csv";
inline constexpr std::string_view kMessages = "messages.csv";
inline constexpr std::string_view kParticles = "particles.csv";

// Every file a run may write, in the order of the README's table.
inline constexpr std::array<std::string_view, 13> kFiles = {
    kScenario, kProvenance, kSummary, kErrorsSketch, kConsistency, kNeesSeries, kErrorsBin,
    kTruth,    kEstimates,  kErrors,  kSensors,      kMessages,    kParticles};

// An opponent track's object name in estimates.csv: this prefix and the track's id.
inline constexpr std::string_view kOpponentTrackPrefix = "opponent:";
inline bool is_opponent_track(std::string_view object) {
  return object.substr(0, kOpponentTrackPrefix.size()) == kOpponentTrackPrefix;
}

inline const std::vector<std::string>& truth_columns() {
  static const std::vector<std::string> c{"t", "object", "x", "y", "theta", "vx", "vy", "omega"};
  return c;
}
inline const std::vector<std::string>& estimates_columns() {
  static const std::vector<std::string> c{"t",        "observer",  "object",     "x",         "y",
                                          "theta",    "vx",        "vy",         "omega",     "cov_xx",
                                          "cov_xy",   "cov_yy",    "cov_theta",  "cov_vxvx",  "cov_vxvy",
                                          "cov_vyvy", "cov_omega", "cov_xtheta", "cov_ytheta"};
  return c;
}
inline const std::vector<std::string>& errors_columns() {
  static const std::vector<std::string> c{"t", "observer", "target", "quantity", "error"};
  return c;
}
inline const std::vector<std::string>& sensors_columns() {
  static const std::vector<std::string> c{"t", "robot", "kind", "x", "y", "theta", "true_x", "true_y", "true_theta"};
  return c;
}
inline const std::vector<std::string>& messages_columns() {
  static const std::vector<std::string> c{"sent_t", "sender", "receiver", "network_state", "delivered", "latency"};
  return c;
}
inline const std::vector<std::string>& particles_columns() {
  static const std::vector<std::string> c{"t", "observer", "filter", "x", "y", "weight"};
  return c;
}

// A figure `wmsim plot RUN_DIR --over-time` draws into a finished run's folder: time-TARGET.png.
inline bool is_run_figure(std::string_view name) {
  constexpr std::string_view prefix = "time-", suffix = ".png";
  return name.size() > prefix.size() + suffix.size() && name.substr(0, prefix.size()) == prefix &&
         name.substr(name.size() - suffix.size()) == suffix && name.find('/') == std::string_view::npos;
}

// Whether a folder entry is a file a run writes (or one of its files under its temporary name):
// what replacing an earlier run may remove.
inline bool is_run_file(std::string_view name) {
  constexpr std::string_view partial = ".partial";
  if (name.size() > partial.size() && name.substr(name.size() - partial.size()) == partial) {
    name.remove_suffix(partial.size());
  }
  for (std::string_view f : kFiles)
    if (f == name) return true;
  return is_run_figure(name);
}

}  // namespace wmsim::run_layout
