#include "comms/shifted_gamma.hpp"

#include <boost/math/special_functions/gamma.hpp>

#include <cmath>
#include <limits>

namespace wmsim {

double regularized_gamma_p(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (std::isinf(x)) return 1.0;
  return boost::math::gamma_p(a, x);
}

}  // namespace wmsim
