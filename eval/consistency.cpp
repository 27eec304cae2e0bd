#include "eval/consistency.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "base/csv.hpp"
#include "base/errors.hpp"
#include "base/files.hpp"

namespace wmsim {

namespace {

const std::vector<std::string> kColumns = {"variant", "network",  "target_kind", "quantity", "dof",
                                           "n",       "nees_sum", "inside_95",   "singular"};

double nan() { return std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

double nees2(Vec2 e, const Cov2& P) {
  const double det = P.xx * P.yy - P.xy * P.xy;
  if (!(P.xx > 0.0) || !(P.yy > 0.0) || !(det > 0.0) || !std::isfinite(det)) return nan();
  return (P.yy * e.x * e.x - 2.0 * P.xy * e.x * e.y + P.xx * e.y * e.y) / det;
}

double nees_pose(const Pose2& estimate, const Pose2& truth, const PoseCov& P) {
  const Vec2 e = estimate.p - truth.p;
  const double position = nees2(e, P.position);
  if (std::isnan(position)) return nan();
  // k = P_pp^-1 c with c the cross terms; the heading's variance given the position is
  // theta - c'k, its error given the position's dtheta - k'e.
  const Cov2& A = P.position;
  const double det = A.xx * A.yy - A.xy * A.xy;
  const double kx = (A.yy * P.xtheta - A.xy * P.ytheta) / det;
  const double ky = (A.xx * P.ytheta - A.xy * P.xtheta) / det;
  const double conditional = P.theta - (P.xtheta * kx + P.ytheta * ky);
  if (!(conditional > 0.0) || !std::isfinite(conditional)) return nan();
  const double r = wrap_angle(estimate.theta - truth.theta) - (kx * e.x + ky * e.y);
  return position + r * r / conditional;
}

double chi_square_quantile(double p, double dof) {
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

TargetKind nees_kind(NeesTarget t) {
  switch (t) {
    case NeesTarget::self_pose:
      return TargetKind::self;
    case NeesTarget::teammate_pose:
      return TargetKind::teammate;
    default:
      return TargetKind::ball;
  }
}

Quantity nees_quantity(NeesTarget t) {
  switch (t) {
    case NeesTarget::ball_position:
      return Quantity::position;
    case NeesTarget::ball_velocity:
      return Quantity::velocity;
    default:
      return Quantity::pose;
  }
}

int nees_dof(NeesTarget t) { return nees_quantity(t) == Quantity::pose ? 3 : 2; }

void NeesSums::add(double nees, double threshold) {
  if (!std::isfinite(nees)) {
    ++singular;
    return;
  }
  ++n;
  sum += nees;
  if (nees <= threshold) ++inside;
}

NeesSums& NeesSums::operator+=(const NeesSums& o) {
  n += o.n;
  sum += o.sum;
  inside += o.inside;
  singular += o.singular;
  return *this;
}

NeesVerdict judge_nees(const NeesSums& s, int dof) {
  NeesVerdict v;
  if (s.n == 0) {
    v.mean = v.band_lo = v.band_hi = v.inside_share = nan();
    return v;
  }
  const double n = static_cast<double>(s.n), k = n * dof;
  v.mean = s.sum / n;
  v.band_lo = chi_square_quantile(0.025, k) / n;
  v.band_hi = chi_square_quantile(0.975, k) / n;
  v.inside_share = static_cast<double>(s.inside) / n;
  v.in_band = v.mean >= v.band_lo && v.mean <= v.band_hi;
  return v;
}

void write_consistency_csv(const std::string& path, std::string_view variant, std::string_view network,
                           const NeesTable& table) {
  CsvWriter w(path, kColumns);
  for (NeesTarget t : kNeesTargets) {
    const NeesSums& s = table[static_cast<std::size_t>(t)];
    if (s.n == 0 && s.singular == 0) continue;
    w.cell(variant).cell(network).cell(target_kind_name(nees_kind(t))).cell(quantity_name(nees_quantity(t)));
    w.cell(static_cast<long long>(nees_dof(t))).cell(static_cast<long long>(s.n)).cell(s.sum);
    w.cell(static_cast<long long>(s.inside)).cell(static_cast<long long>(s.singular));
    w.end_row();
  }
  w.commit();
}

double nees_series_period(double duration) { return std::max(1.0, std::ceil(duration / kNeesSeriesMaxTimes)); }

std::string NeesTrack::column() const {
  const std::string name(enum_name(target));
  return target == NeesTarget::teammate_pose ? name + ":" + observer + ":" + object : name + ":" + observer;
}

std::size_t NeesSeries::track(NeesTarget target, const std::string& observer, const std::string& object) {
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const NeesTrack& t = tracks[i];
    if (t.target == target && t.observer == observer && t.object == object) return i;
  }
  tracks.push_back({target, observer, object, std::vector<double>(times.size(), kNeesNotScored)});
  return tracks.size() - 1;
}

void write_nees_series_csv(const std::string& path, const NeesSeries& series) {
  std::string out = "t";
  for (const NeesTrack& t : series.tracks) out += "," + t.column();
  out += "\n";
  char buf[40];
  for (std::size_t k = 0; k < series.times.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f", series.times[k]);
    out += buf;
    for (const NeesTrack& t : series.tracks) {
      out += ',';
      const double x = k < t.nees.size() ? t.nees[k] : kNeesNotScored;
      if (x == kNeesNotScored) continue;
      if (!std::isfinite(x)) {
        out += "nan";
        continue;
      }
      std::snprintf(buf, sizeof buf, "%.6g", x);
      out += buf;
    }
    out += '\n';
  }
  write_file_atomically(path, out);
}

NeesSeries read_nees_series_csv(const std::string& path) {
  const CsvTable t = CsvTable::read(path, {"t"});
  NeesSeries s;
  const std::size_t tcol = t.column("t");
  std::vector<std::size_t> cols;
  for (std::size_t c = 0; c < t.header().size(); ++c) {
    if (c == tcol) continue;
    const std::string& h = t.header()[c];
    const auto a = h.find(':');
    const std::string name = h.substr(0, a);
    const std::optional<NeesTarget> target = enum_from_name<NeesTarget>(name);
    const std::string rest = a == std::string::npos ? std::string() : h.substr(a + 1);
    const auto b = rest.find(':');
    const bool mate = target && *target == NeesTarget::teammate_pose;
    if (!target || rest.empty() || (mate != (b != std::string::npos))) {
      throw InputError(path + ":1: column '" + h +
                       "': expected self_pose:OBSERVER, teammate_pose:OBSERVER:TEAMMATE, ball_position:OBSERVER or "
                       "ball_velocity:OBSERVER");
    }
    s.tracks.push_back({*target, mate ? rest.substr(0, b) : rest, mate ? rest.substr(b + 1) : rest, {}});
    cols.push_back(c);
  }
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double time = t.number(r, tcol);
    if (!std::isfinite(time) || (!s.times.empty() && !(time > s.times.back()))) {
      throw InputError(path + ":" + std::to_string(r + 2) + ": t " + std::string(t.text(r, tcol)) +
                       " is not finite or not after the row before");
    }
    s.times.push_back(time);
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const std::string_view cell = t.text(r, cols[i]);
      double x = kNeesNotScored;
      if (cell == "nan") {
        x = std::nan("");
      } else if (!cell.empty()) {
        x = t.number(r, cols[i]);
        if (!(x >= 0) || !std::isfinite(x)) {
          throw InputError(path + ":" + std::to_string(r + 2) + ": column '" + t.header()[cols[i]] + "': '" +
                           std::string(cell) + "' is not a NEES (a finite number 0 or more, nan, or empty)");
        }
      }
      s.tracks[i].nees.push_back(x);
    }
  }
  return s;
}

NeesTable read_consistency_csv(const std::string& path) {
  const CsvTable t = CsvTable::read(path, kColumns);
  std::vector<std::size_t> col;
  for (const auto& c : kColumns) col.push_back(t.column(c));
  NeesTable table{};
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string where = path + ":" + std::to_string(r + 2) + ": ";
    const std::string_view kind = t.text(r, col[2]), quantity = t.text(r, col[3]);
    const NeesTarget* target = nullptr;
    for (const NeesTarget& c : kNeesTargets) {
      if (target_kind_name(nees_kind(c)) == kind && quantity_name(nees_quantity(c)) == quantity) target = &c;
    }
    if (!target) {
      throw InputError(where + "target '" + std::string(kind) + " " + std::string(quantity) +
                       "' is not one of self pose, teammate pose, ball position or ball velocity");
    }
    auto count = [&](std::size_t c) {
      const double x = t.number(r, col[c]);
      if (!(x >= 0) || x != std::floor(x) || x > 1e15) {
        throw InputError(where + "column '" + kColumns[c] + "': '" + std::string(t.text(r, col[c])) +
                         "' is not a count");
      }
      return static_cast<std::size_t>(x);
    };
    if (count(4) != static_cast<std::size_t>(nees_dof(*target))) {
      throw InputError(where + "dof " + std::string(t.text(r, col[4])) + " is not " +
                       std::to_string(nees_dof(*target)) + " for " + std::string(kind) + " " + std::string(quantity));
    }
    NeesSums s;
    s.n = count(5);
    s.sum = t.number(r, col[6]);
    s.inside = count(7);
    s.singular = count(8);
    if (!(s.sum >= 0) || !std::isfinite(s.sum) || s.inside > s.n) {
      throw InputError(where + "nees_sum must be finite and non-negative and inside_95 at most n");
    }
    table[static_cast<std::size_t>(*target)] += s;
  }
  return table;
}

}  // namespace wmsim
