#pragma once
// `wmsim export RUN_DIR --mcap FILE.mcap`: a finished run folder as an MCAP file for Foxglove
// (docs/mcap.md). Channels, all JSON-encoded:
//   /scene                      foxglove.SceneUpdate, once: the field, walls and landmarks, the true
//                               robots and ball (locked to their /tf frames)
//   /scene/estimates            foxglove.SceneUpdate: each robot's estimates as translucent ghosts
//                               with 2-sigma covariance ellipses, at each estimate time
//   /tf                         foxglove.FrameTransform: world -> each robot's frame and the ball's
//   /estimates/OBSERVER/OBJECT  foxglove.PoseInFrame: one per estimates.csv row
//   /particles/OBSERVER/FILTER  foxglove.PosesInFrame: one cloud per message (record level particles)
//   /errors/OBSERVER/TARGET/QUANTITY  wmsim.ErrorSample: errors.csv
//   /sensors/ROBOT              wmsim.SensorReading: sensors.csv
//   /messages                   wmsim.RadioMessage: messages.csv, at the time sent
// Log and publish times are simulated times in nanoseconds: 0 is the run's start (t = 0 s).
// The file is a pure function of the run folder.

#include <cstddef>
#include <cstdint>
#include <string>

namespace wmsim {

struct McapExportStats {
  std::uint64_t messages = 0;
  std::uint32_t channels = 0;
  std::uint32_t chunks = 0;
  std::uint64_t bytes = 0;
};

// Writes FILE through FILE.partial, renamed once whole. InputError (with nothing written) for a
// missing run folder, an unfinished run (no summary.csv), a run recorded below level errors (no
// truth.csv) or a table that does not read; std::runtime_error when the file cannot be written.
McapExportStats export_run_mcap(const std::string& run_dir, const std::string& out_path,
                                std::size_t chunk_bytes = 1u << 20);

}  // namespace wmsim
