#pragma once
// The CSV recordings of a run (README "Outputs of a run"), by record level: one writer per file,
// with the layouts of model/run_layout.hpp. Each file is written under its .partial name and
// renamed by commit().

#include <memory>
#include <string>
#include <vector>

#include "base/csv.hpp"
#include "wmsim/types.hpp"
#include "model/params.hpp"
#include "comms/network.hpp"
#include "physics/world.hpp"
#include "sensors/sensors.hpp"
#include "estimators/world_model.hpp"
#include "sim/run.hpp"

namespace wmsim {

class Recorder {
 public:
  // Opens the files of `level` in dir; robot names come from the scenario (copied).
  Recorder(const std::string& dir, RecordLevel level, const Scenario& s);

  // Up to kParticlesPerFilter particles of each cloud: a systematic subsample (every k-th) of
  // the resampled, equally weighted particles, each with weight 1/count of what is written.
  static constexpr std::size_t kParticlesPerFilter = 40;
  void particles(double t, RobotId observer, const std::vector<ParticleSample>& cloud);
  void estimate(double t, RobotId observer, const std::string& object, const ObjectEstimate& e);
  void truth(double t, const std::string& object, const BodyState& b);
  void sensors(double t, const SensorFrame& f, const SensorTruth& tr);
  void message(TimeNs sent, RobotId sender, const Delivery& d);
  // Closes every file and renames it to its real name.
  void commit();

 private:
  const std::string& name(RobotId i) const { return names_[static_cast<std::size_t>(i)]; }

  std::vector<std::string> names_;
  std::unique_ptr<CsvWriter> truth_, sensors_, messages_, estimates_, particles_;
  const std::string self_ = "self", ball_ = "ball";
};

}  // namespace wmsim
