#include "replay/recording.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <unordered_map>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "model/run_layout.hpp"

namespace wmsim::replay {
namespace {

namespace fs = std::filesystem;

// Data rows start on line 2 (CsvTable rejects blank lines, so the mapping is exact).
std::string where(const CsvTable& t, std::size_t row) { return t.path() + ":" + std::to_string(row + 2) + ": "; }

// A finite number; an empty cell gives NaN where allowed.
double finite(const CsvTable& t, std::size_t row, std::size_t col, bool allow_empty = false) {
  const double x = t.number(row, col, allow_empty);
  if (std::isinf(x) || (std::isnan(x) && !t.text(row, col).empty()))
    throw InputError(where(t, row) + "column '" + t.header()[col] + "': '" + std::string(t.text(row, col)) +
                     "' is not a finite number");
  return x;
}

double time_cell(const CsvTable& t, std::size_t row, std::size_t col) {
  const double x = finite(t, row, col);
  if (x < 0.0)
    throw InputError(where(t, row) + "column '" + t.header()[col] + "': time " + std::string(t.text(row, col)) +
                     " is negative");
  return x;
}

class Names {
 public:
  Names(const std::vector<std::string>& robots, const std::vector<std::string>& opponents)
      : robots_(robots), opponents_(opponents) {
    for (int i = 0; i < static_cast<int>(robots.size()); ++i) index_.emplace(robots[i], i);
    for (int i = 0; i < static_cast<int>(opponents.size()); ++i) opponent_index_.emplace(opponents[i], i);
  }
  // A robot's index; InputError naming the allowed names otherwise.
  int robot(const CsvTable& t, std::size_t row, std::size_t col) const {
    const auto it = index_.find(t.text(row, col));
    if (it == index_.end()) throw unknown(t, row, col, false, false);
    return it->second;
  }
  // A robot's index, or the ball's (robots.size()); `self` stands for the observer where given.
  int object(const CsvTable& t, std::size_t row, std::size_t col, int observer = -1) const {
    const std::string_view s = t.text(row, col);
    if (s == "ball") return static_cast<int>(robots_.size());
    if (s == "self" && observer >= 0) return observer;
    const auto it = index_.find(s);
    if (it == index_.end()) throw unknown(t, row, col, true, false);
    return it->second;
  }
  // What a truth.csv row is of: an object's index (robots, then the ball), or -1 with *opponent
  // set to the opponent's index.
  int truth_object(const CsvTable& t, std::size_t row, std::size_t col, int* opponent) const {
    const std::string_view s = t.text(row, col);
    *opponent = -1;
    if (s == "ball") return static_cast<int>(robots_.size());
    if (const auto it = index_.find(s); it != index_.end()) return it->second;
    if (const auto it = opponent_index_.find(s); it != opponent_index_.end()) {
      *opponent = it->second;
      return -1;
    }
    throw unknown(t, row, col, true, true);
  }

 private:
  InputError unknown(const CsvTable& t, std::size_t row, std::size_t col, bool ball, bool opponents) const {
    std::string allowed;
    for (const auto& r : robots_) allowed += (allowed.empty() ? "" : ", ") + r;
    if (ball) allowed += ", ball";
    if (opponents)
      for (const auto& r : opponents_) allowed += ", " + r;
    return InputError(where(t, row) + "column '" + t.header()[col] + "': '" + std::string(t.text(row, col)) +
                      "' is not one of the scenario's " + (ball ? "objects" : "robots") + " (" + allowed + ")");
  }
  const std::vector<std::string>& robots_;
  const std::vector<std::string>& opponents_;
  std::unordered_map<std::string_view, int> index_, opponent_index_;
};

// Truth rows come at the run's periods, from 0 to its duration: anything else is not this run's.
void check_period_time(const CsvTable& t, std::size_t row, std::size_t col, double time, const Scenario& s) {
  const double k = std::round(time / s.period);
  const double last = std::floor(s.duration / s.period + 1e-9);
  if (!(std::abs(time - k * s.period) <= 2e-6) || k > last) {
    throw InputError(where(t, row) + "column '" + t.header()[col] + "': time " + std::string(t.text(row, col)) +
                     " is not one of the run's periods (multiples of " + format_number(s.period) + " s from 0 to " +
                     format_number(last * s.period) + " s)");
  }
}

void read_truth(Recording& rec, const Names& names, const std::string& path, const Scenario& scenario) {
  const CsvTable t = CsvTable::read(path, run_layout::truth_columns());
  if (t.rows() == 0) throw InputError(path + ": no rows (the recording is empty)");
  const std::size_t ct = t.column("t"), co = t.column("object"), cx = t.column("x"), cy = t.column("y"),
                    cth = t.column("theta"), cvx = t.column("vx"), cvy = t.column("vy"), cw = t.column("omega");
  rec.truth.assign(rec.objects(), {});
  rec.opponent_truth.assign(rec.opponents.size(), {});
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double time = time_cell(t, r, ct);
    check_period_time(t, r, ct, time, scenario);
    int opponent = -1;
    const int obj = names.truth_object(t, r, co, &opponent);
    const Pose2 pose{{finite(t, r, cx), finite(t, r, cy)}, finite(t, r, cth)};
    finite(t, r, cvx);
    finite(t, r, cvy);
    finite(t, r, cw);
    (obj >= 0 ? rec.truth[obj] : rec.opponent_truth[opponent]).add(time, pose);
  }
  rec.t_begin = INFINITY;
  rec.t_end = -INFINITY;
  auto span = [&](PoseTrack& track, const std::string& what) {
    if (track.empty()) throw InputError(path + ": no rows for " + what);
    track.sort();
    rec.t_begin = std::min(rec.t_begin, track.t_first());
    rec.t_end = std::max(rec.t_end, track.t_last());
  };
  for (int k = 0; k < rec.objects(); ++k)
    span(rec.truth[k], k == rec.ball() ? std::string("the ball") : "robot '" + rec.robots[k] + "'");
  for (std::size_t k = 0; k < rec.opponents.size(); ++k)
    span(rec.opponent_truth[k], "opponent '" + rec.opponents[k] + "'");
}

// The id of an opponent track's object name (run_layout::kOpponentTrackPrefix and a whole number).
int track_id(const CsvTable& t, std::size_t row, std::size_t col) {
  const std::string_view s = t.text(row, col), digits = s.substr(run_layout::kOpponentTrackPrefix.size());
  int id = -1;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || id < 0)
    throw InputError(where(t, row) + "column '" + t.header()[col] + "': '" + std::string(s) +
                     "' is not an opponent track (" + std::string(run_layout::kOpponentTrackPrefix) +
                     "<id>, the id a whole number)");
  return id;
}

void read_estimates(Recording& rec, const Names& names, const std::string& path) {
  const CsvTable t = CsvTable::read(path, {"t", "observer", "object", "x", "y", "theta"});
  const std::size_t ct = t.column("t"), cobs = t.column("observer"), co = t.column("object"), cx = t.column("x"),
                    cy = t.column("y"), cth = t.column("theta");
  rec.estimates.assign(static_cast<std::size_t>(rec.objects()) * rec.robots.size(), {});
  // Recordings made before the covariance columns existed have none.
  const auto& h = t.header();
  rec.has_covariances = std::find(h.begin(), h.end(), "cov_xx") != h.end() &&
                        std::find(h.begin(), h.end(), "cov_xy") != h.end() &&
                        std::find(h.begin(), h.end(), "cov_yy") != h.end();
  rec.covariances.assign(rec.estimates.size(), {});
  const std::size_t cxx = rec.has_covariances ? t.column("cov_xx") : 0,
                    cxy = rec.has_covariances ? t.column("cov_xy") : 0,
                    cyy = rec.has_covariances ? t.column("cov_yy") : 0;
  // Opponent tracks: their rows (observer, time, row) are gathered, then grouped into reports.
  const bool has_velocity =
      std::find(h.begin(), h.end(), "vx") != h.end() && std::find(h.begin(), h.end(), "vy") != h.end();
  const std::size_t cvx = has_velocity ? t.column("vx") : 0, cvy = has_velocity ? t.column("vy") : 0;
  struct TrackRow {
    int observer;
    double t;
    std::size_t row;
    RecordedOpponentTrack track;
  };
  std::vector<TrackRow> track_rows;
  std::vector<std::vector<double>> report_times(rec.robots.size());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double time = time_cell(t, r, ct);
    const int observer = names.robot(t, r, cobs);
    std::vector<double>& times = report_times[observer];
    if (times.empty() || times.back() != time) times.push_back(time);
    if (run_layout::is_opponent_track(t.text(r, co))) {
      const int id = track_id(t, r, co);
      finite(t, r, cth, true);
      RecordedOpponentTrack track{id, {finite(t, r, cx), finite(t, r, cy)}, {NAN, NAN}, NAN, NAN, NAN};
      if (has_velocity) track.v = {finite(t, r, cvx, true), finite(t, r, cvy, true)};
      if (rec.has_covariances) {
        const double xx = finite(t, r, cxx, true), xy = finite(t, r, cxy, true), yy = finite(t, r, cyy, true);
        if (!std::isnan(xx) && !std::isnan(xy) && !std::isnan(yy)) {
          track.xx = xx;
          track.xy = xy;
          track.yy = yy;
        }
      }
      track_rows.push_back({observer, time, r, track});
      continue;
    }
    const int obj = names.object(t, r, co, observer);
    const double theta = finite(t, r, cth, true);
    rec.estimates[observer * rec.objects() + obj].add(
        time, {{finite(t, r, cx), finite(t, r, cy)}, std::isnan(theta) ? 0.0 : theta});
    if (rec.has_covariances) {
      const double xx = finite(t, r, cxx, true), xy = finite(t, r, cxy, true), yy = finite(t, r, cyy, true);
      if (!std::isnan(xx) && !std::isnan(xy) && !std::isnan(yy)) {
        rec.covariances[observer * rec.objects() + obj].add({time, xx, xy, yy});
      }
    }
  }
  for (auto& track : rec.estimates) track.sort();
  for (auto& track : rec.covariances) track.sort();

  std::stable_sort(track_rows.begin(), track_rows.end(), [](const TrackRow& a, const TrackRow& b) {
    if (a.observer != b.observer) return a.observer < b.observer;
    if (a.t != b.t) return a.t < b.t;
    return a.track.id < b.track.id;
  });
  rec.has_opponent_tracks = !track_rows.empty();
  rec.opponent_tracks.reserve(track_rows.size());
  rec.opponent_reports.assign(rec.robots.size(), {});
  std::size_t next = 0;
  for (int o = 0; o < static_cast<int>(rec.robots.size()); ++o) {
    std::vector<double>& times = report_times[o];
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    auto& reports = rec.opponent_reports[o];
    reports.reserve(times.size());
    for (const double time : times) {
      const std::size_t begin = rec.opponent_tracks.size();
      for (; next < track_rows.size() && track_rows[next].observer == o && track_rows[next].t == time; ++next) {
        const TrackRow& row = track_rows[next];
        if (rec.opponent_tracks.size() > begin && rec.opponent_tracks.back().id == row.track.id)
          throw InputError(where(t, row.row) + "column 'object': '" + std::string(t.text(row.row, co)) + "' twice in " +
                           rec.robots[o] + "'s report at t = " + std::string(t.text(row.row, ct)) + " s");
        rec.opponent_tracks.push_back(row.track);
      }
      reports.push_back({time, begin, rec.opponent_tracks.size()});
    }
  }
  rec.has_estimates = true;
}

void read_sensors(Recording& rec, const Names& names, const std::string& path) {
  const CsvTable t = CsvTable::read(path, run_layout::sensors_columns());
  const std::size_t ct = t.column("t"), crob = t.column("robot"), ck = t.column("kind"), cx = t.column("x"),
                    cy = t.column("y"), cth = t.column("theta");
  rec.vision.assign(rec.robots.size(), {});
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double time = time_cell(t, r, ct);
    const int robot = names.robot(t, r, crob);
    const std::string_view kind = t.text(r, ck);
    DetectionKind k;
    if (kind == "landmark")
      k = DetectionKind::landmark;
    else if (kind == "ball")
      k = DetectionKind::ball;
    else if (kind == "teammate")
      k = DetectionKind::teammate;
    else if (kind == "opponent")
      k = DetectionKind::opponent;
    else if (kind == "odometry" || kind == "compass") {
      finite(t, r, cx, true);
      finite(t, r, cy, true);
      finite(t, r, cth, true);
      continue;
    } else {
      throw InputError(where(t, r) + "column 'kind': '" + std::string(kind) +
                       "' is not one of odometry, compass, landmark, ball, teammate, opponent");
    }
    rec.vision[robot].push_back({time, k, {finite(t, r, cx), finite(t, r, cy)}});
  }
  for (auto& v : rec.vision)
    if (!std::is_sorted(v.begin(), v.end(), [](const Detection& a, const Detection& b) { return a.t < b.t; }))
      std::stable_sort(v.begin(), v.end(), [](const Detection& a, const Detection& b) { return a.t < b.t; });
  rec.has_sensors = true;
}

void read_messages(Recording& rec, const Names& names, const std::string& path) {
  const CsvTable t = CsvTable::read(path, run_layout::messages_columns());
  const std::size_t ct = t.column("sent_t"), cs = t.column("sender"), cr = t.column("receiver"),
                    cn = t.column("network_state"), cd = t.column("delivered"), cl = t.column("latency");
  rec.messages.reserve(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    MessageRow m;
    m.sent_t = time_cell(t, r, ct);
    m.sender = names.robot(t, r, cs);
    m.receiver = names.robot(t, r, cr);
    const std::string_view state = t.text(r, cn);
    const std::optional<SentState> known = enum_from_name<SentState>(state);
    if (!known)
      throw InputError(where(t, r) + "column 'network_state': '" + std::string(state) +
                       "' is not good, bad, trace or ns3");
    m.state = *known;
    const double d = finite(t, r, cd);
    if (d != 0.0 && d != 1.0)
      throw InputError(where(t, r) + "column 'delivered': '" + std::string(t.text(r, cd)) + "' is not 0 or 1");
    m.delivered = d == 1.0;
    m.latency_s = finite(t, r, cl, !m.delivered);
    if (m.delivered && m.latency_s < 0.0)
      throw InputError(where(t, r) + "column 'latency': " + std::string(t.text(r, cl)) + " is negative");
    if (m.delivered) rec.max_latency_s = std::max(rec.max_latency_s, m.latency_s);
    rec.messages.push_back(m);
  }
  std::stable_sort(rec.messages.begin(), rec.messages.end(),
                   [](const MessageRow& a, const MessageRow& b) { return a.sent_t < b.sent_t; });
  rec.has_messages = true;
  index_messages(rec);
}

void read_particles(Recording& rec, const Names& names, const std::string& path) {
  const CsvTable t = CsvTable::read(path, run_layout::particles_columns());
  const std::size_t ct = t.column("t"), cobs = t.column("observer"), cf = t.column("filter"), cx = t.column("x"),
                    cy = t.column("y"), cw = t.column("weight");
  rec.clouds.assign(static_cast<std::size_t>(rec.objects()) * rec.robots.size(), {});
  rec.particles.reserve(t.rows());
  // Consecutive rows of one (t, observer, filter) form one cloud.
  int key = -1;
  double cloud_t = NAN;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double time = time_cell(t, r, ct);
    const int observer = names.robot(t, r, cobs);
    const int k = observer * rec.objects() + names.object(t, r, cf, observer);
    const double w = finite(t, r, cw);
    if (w < 0.0) throw InputError(where(t, r) + "column 'weight': " + std::string(t.text(r, cw)) + " is negative");
    if (k != key || time != cloud_t) {
      rec.clouds[k].push_back({time, rec.particles.size(), rec.particles.size()});
      key = k;
      cloud_t = time;
    }
    rec.particles.push_back(
        {static_cast<float>(finite(t, r, cx)), static_cast<float>(finite(t, r, cy)), static_cast<float>(w)});
    rec.clouds[k].back().end = rec.particles.size();
  }
  for (auto& c : rec.clouds)
    std::stable_sort(c.begin(), c.end(), [](const ParticleCloud& a, const ParticleCloud& b) { return a.t < b.t; });
  rec.has_particles = true;
}

}  // namespace

void PoseTrack::sort() {
  auto by_t = [](const Sample& a, const Sample& b) { return a.t < b.t; };
  if (!std::is_sorted(samples_.begin(), samples_.end(), by_t)) std::stable_sort(samples_.begin(), samples_.end(), by_t);
}

void CovarianceTrack::sort() {
  std::stable_sort(samples_.begin(), samples_.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });
}

const CovarianceTrack::Sample* CovarianceTrack::at(double t, double max_age_s) const {
  const auto later =
      std::upper_bound(samples_.begin(), samples_.end(), t, [](double x, const Sample& s) { return x < s.t; });
  if (later == samples_.begin() || (later - 1)->t < t - max_age_s) return nullptr;
  return &*(later - 1);
}

bool PoseTrack::at(double t, double hold_s, Pose2* pose) const {
  if (samples_.empty()) return false;
  if (t <= samples_.front().t) {
    if (t < samples_.front().t - hold_s) return false;
    *pose = samples_.front().pose;
    return true;
  }
  if (t >= samples_.back().t) {
    if (t > samples_.back().t + hold_s) return false;
    *pose = samples_.back().pose;
    return true;
  }
  const auto it =
      std::upper_bound(samples_.begin(), samples_.end(), t, [](double x, const Sample& s) { return x < s.t; });
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double dt = b.t - a.t;
  const double f = dt > 0.0 ? (t - a.t) / dt : 1.0;
  pose->p = a.pose.p + f * (b.pose.p - a.pose.p);
  pose->theta = wrap_angle(a.pose.theta + f * wrap_angle(b.pose.theta - a.pose.theta));
  return true;
}

void require_whole_run(const std::string& run_dir) {
  const fs::path dir(run_dir);
  std::error_code ec;
  const auto promised = [&](std::string_view file, std::string_view because) {
    if (!fs::exists(dir / file, ec)) {
      throw InputError((dir / file).string() + ": missing, though the run has " + std::string(because) +
                       " (a run recorded at that level writes both); the folder is not a whole run");
    }
  };
  if (fs::exists(dir / run_layout::kTruth, ec)) {
    promised(run_layout::kEstimates, run_layout::kTruth);
    promised(run_layout::kErrors, run_layout::kTruth);
  }
  if (fs::exists(dir / run_layout::kSensors, ec)) promised(run_layout::kMessages, run_layout::kSensors);
  if (fs::exists(dir / run_layout::kMessages, ec)) promised(run_layout::kSensors, run_layout::kMessages);
}

Recording read_recording(const std::string& run_dir, const Scenario& scenario) {
  Recording rec;
  for (const auto& r : scenario.robots.team) rec.robots.push_back(r.name);
  if (rec.robots.empty()) throw InputError("the scenario has no robots");
  for (const auto& r : scenario.opponents.team) rec.opponents.push_back(r.name);
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) throw InputError(run_dir + ": not a folder (the run to render)");
  const Names names(rec.robots, rec.opponents);
  const fs::path dir(run_dir);
  const std::string truth = (dir / run_layout::kTruth).string();
  if (!fs::exists(truth, ec))
    throw InputError(truth + ": missing; record the run with --record errors or more to render it");
  read_truth(rec, names, truth, scenario);
  auto optional = [&](std::string_view file, void (*read)(Recording&, const Names&, const std::string&)) {
    const std::string p = (dir / file).string();
    if (fs::exists(p, ec)) read(rec, names, p);
  };
  optional(run_layout::kEstimates, read_estimates);
  optional(run_layout::kSensors, read_sensors);
  optional(run_layout::kMessages, read_messages);
  optional(run_layout::kParticles, read_particles);
  return rec;
}

bool latest_detections(const Recording& rec, int robot, double t, double max_age_s, std::size_t* begin,
                       std::size_t* end) {
  if (!rec.has_sensors) return false;
  const auto& v = rec.vision[robot];
  const auto later = std::upper_bound(v.begin(), v.end(), t, [](double x, const Detection& d) { return x < d.t; });
  if (later == v.begin()) return false;
  const double ts = (later - 1)->t;
  if (ts < t - max_age_s) return false;
  const auto first = std::lower_bound(v.begin(), later, ts, [](const Detection& d, double x) { return d.t < x; });
  *begin = static_cast<std::size_t>(first - v.begin());
  *end = static_cast<std::size_t>(later - v.begin());
  return true;
}

const OpponentReport* latest_opponent_report(const Recording& rec, int observer, double t, double max_age_s) {
  if (!rec.has_estimates) return nullptr;
  const auto& r = rec.opponent_reports[observer];
  const auto later = std::upper_bound(r.begin(), r.end(), t, [](double x, const OpponentReport& p) { return x < p.t; });
  if (later == r.begin() || (later - 1)->t < t - max_age_s) return nullptr;
  return &*(later - 1);
}

const ParticleCloud* latest_cloud(const Recording& rec, int observer, int object, double t, double max_age_s) {
  if (!rec.has_particles) return nullptr;
  const auto& c = rec.clouds_of(observer, object);
  const auto later = std::upper_bound(c.begin(), c.end(), t, [](double x, const ParticleCloud& p) { return x < p.t; });
  if (later == c.begin() || (later - 1)->t < t - max_age_s) return nullptr;
  return &*(later - 1);
}

void index_messages(Recording& rec) {
  std::size_t robots = rec.robots.size();
  for (const MessageRow& m : rec.messages) robots = std::max(robots, static_cast<std::size_t>(m.receiver) + 1);
  rec.messages_to.assign(robots, {});
  for (std::size_t i = 0; i < rec.messages.size(); ++i)
    rec.messages_to[static_cast<std::size_t>(rec.messages[i].receiver)].push_back(static_cast<std::uint32_t>(i));
}

}  // namespace wmsim::replay
