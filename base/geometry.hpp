#pragma once
// 2-D geometry beyond the public value types (wmsim/types.hpp): occlusion and covariance ellipses.

#include <algorithm>
#include <cmath>

#include "wmsim/types.hpp"

namespace wmsim {

// Exactly norm(d) < r (the correctly rounded std::hypot), without the hypot wherever the squares
// decide it: far from the boundary, |d|^2 against r^2 is certain despite their rounding (a relative
// band of 1e-9 holds far more than it); within the band, and for values the squares cannot hold
// (infinite, NaN, overflowing), it is hypot itself. For the loops over pairs that grow with the
// team, where hypot was most of the time. Most pairs of those loops are farther apart than r
// along x or y, and are answered by that alone (|d| >= |d.x|, and hypot rounds faithfully).
inline bool shorter_than(Vec2 d, double r) {
  if (std::abs(d.x) > r || std::abs(d.y) > r) return false;
  const double d2 = d.x * d.x + d.y * d.y, r2 = r * r;
  if (std::isfinite(d2) && std::isfinite(r2) && r > 0.0 && d2 < 1e300) {
    if (d2 < r2 * (1.0 - 1e-9)) return true;
    if (d2 > r2 * (1.0 + 1e-9)) return false;
  }
  return std::hypot(d.x, d.y) < r;
}

// True when the segment from a to b passes within `radius` of `centre`, strictly between them
// (an object at b hidden from an eye at a by a disc at centre).
inline bool segment_blocked(Vec2 a, Vec2 b, Vec2 centre, double radius) {
  const Vec2 ab = b - a;
  const double len_sq = norm_sq(ab);
  if (len_sq <= 0.0) return false;
  const double s = dot(centre - a, ab) / len_sq;
  if (s <= 0.0 || s >= 1.0) return false;
  return norm_sq(a + s * ab - centre) < radius * radius;
}

// The segment from a to b's bounding box grown by `radius` and a margin far above rounding:
// segment_blocked(a, b, c, r) is false for every r <= radius and every centre c outside it, so
// the loops over bodies ask the exact test only about those inside.
struct SegmentBox {
  SegmentBox(Vec2 a, Vec2 b, double radius)
      : lo_x(std::min(a.x, b.x) - (radius + 1e-6)),
        hi_x(std::max(a.x, b.x) + (radius + 1e-6)),
        lo_y(std::min(a.y, b.y) - (radius + 1e-6)),
        hi_y(std::max(a.y, b.y) + (radius + 1e-6)) {}
  bool outside(Vec2 c) const { return c.x < lo_x || c.x > hi_x || c.y < lo_y || c.y > hi_y; }
  double lo_x, hi_x, lo_y, hi_y;
};

// The 2-sigma ellipse of a 2x2 covariance [xx xy; xy yy]: semi-axes twice the square roots of its
// eigenvalues (a along the major axis, at angle phi from x). `valid` is false when it is not a
// covariance one can draw: a non-finite or non-positive major eigenvalue, or a minor one below
// zero by more than rounding (a singular covariance gives b = 0, the segment it is). One
// computation for the replay and the MCAP export, so they draw the same ellipse.
struct TwoSigmaEllipse {
  double a = 0.0;    ///< m: semi-major axis
  double b = 0.0;    ///< m: semi-minor axis
  double phi = 0.0;  ///< rad: the major axis' angle
  bool valid = false;
};
inline TwoSigmaEllipse two_sigma_ellipse(double xx, double xy, double yy) {
  const double m = 0.5 * (xx + yy), d = std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
  const double l1 = m + d, l2 = m - d;
  TwoSigmaEllipse e;
  e.valid = l1 > 0.0 && l2 >= -1e-9 * l1 && std::isfinite(l1);
  e.a = 2.0 * std::sqrt(std::max(l1, 0.0));
  e.b = 2.0 * std::sqrt(std::max(l2, 0.0));
  e.phi = 0.5 * std::atan2(2.0 * xy, xx - yy);
  return e;
}

}  // namespace wmsim
