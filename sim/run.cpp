#include "sim/run.hpp"

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/csv.hpp"
#include "core/errors.hpp"
#include "core/time.hpp"
#include "physics/world.hpp"
#include "scenarios/scenario_io.hpp"

namespace wmsim {

RecordLevel parse_record_level(const std::string& s) {
  if (s == "summary") return RecordLevel::summary;
  if (s == "errors") return RecordLevel::errors;
  if (s == "full") return RecordLevel::full;
  if (s == "particles") return RecordLevel::particles;
  throw InputError("--record: '" + s + "' is not a record level; allowed: summary, errors, full or particles");
}

const char* to_string(RecordLevel level) {
  switch (level) {
    case RecordLevel::summary: return "summary";
    case RecordLevel::errors: return "errors";
    case RecordLevel::full: return "full";
    case RecordLevel::particles: return "particles";
  }
  return "?";
}

namespace {

// Writes a whole text file under a temporary name, then renames it.
void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

void write_truth_row(CsvWriter& w, double t, const std::string& name, const BodyState& b) {
  w.cell(t).cell(name).cell(b.pose.p.x).cell(b.pose.p.y).cell(b.pose.theta);
  w.cell(b.velocity_in_field.x).cell(b.velocity_in_field.y).cell(b.omega);
  w.end_row();
}

}  // namespace

RunResult run_scenario(const Scenario& scenario, const RunConfig& config) {
  namespace fs = std::filesystem;
  const fs::path dir(config.out_dir);
  fs::create_directories(dir);
  write_file_atomically(dir / "scenario.yaml", scenario_to_yaml(scenario));

  const bool record_errors = config.record >= RecordLevel::errors;
  std::unique_ptr<CsvWriter> truth;
  if (record_errors) {
    truth = std::make_unique<CsvWriter>((dir / "truth.csv").string(),
                                        std::vector<std::string>{"t", "object", "x", "y", "theta", "vx", "vy", "omega"});
  }

  World world(scenario);
  const TimeNs period_ns = seconds_to_ns(scenario.period);
  const TimeNs step_ns = seconds_to_ns(scenario.physics_step);
  const long long steps_per_period = period_ns / step_ns;
  const long long periods = static_cast<long long>(seconds_to_ns(scenario.duration) / period_ns);
  const double period_s = to_seconds(period_ns);
  const int n = world.robot_count();

  RunResult result;
  for (long long k = 0;; ++k) {
    // Period tick at t = k * period: the world has been stepped up to t.
    const TimeNs t_ns = k * period_ns;
    const double t = to_seconds(t_ns);
    if (k > 0) world.apply_ball_random_walk(period_s);
    if (truth) {
      for (int i = 0; i < n; ++i) write_truth_row(*truth, t, scenario.robots.team[static_cast<std::size_t>(i)].name, world.robot(i));
      write_truth_row(*truth, t, "ball", world.ball());
    }
    result.periods = k;
    if (k == periods) break;
    for (long long s = 0; s < steps_per_period; ++s) world.step();
    result.physics_steps += steps_per_period;
  }
  if (truth) truth->commit();
  return result;
}

}  // namespace wmsim
