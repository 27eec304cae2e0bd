#include "eval/consistency.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>

#include "base/csv.hpp"
#include "base/errors.hpp"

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

double nees_pose(const Pose2& estimate, const Pose2& truth, const Cov2& position, double theta_var) {
  if (!(theta_var > 0.0) || !std::isfinite(theta_var)) return nan();
  const double dtheta = wrap_angle(estimate.theta - truth.theta);
  return nees2(estimate.p - truth.p, position) + dtheta * dtheta / theta_var;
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
