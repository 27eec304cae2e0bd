#include "replay/palette.hpp"

#include <cmath>
#include <iterator>

namespace wmsim::replay {
namespace {

constexpr Rgba kPalette[] = {
    {66, 133, 244, 255},  {236, 64, 150, 255}, {0, 216, 240, 255},  {171, 128, 255, 255},
    {245, 245, 245, 255}, {255, 112, 67, 255}, {141, 110, 99, 255}, {200, 230, 60, 255},
};

Rgba hsv(double h, double s, double v) {
  const double c = v * s, x = c * (1.0 - std::fabs(std::fmod(h / 60.0, 2.0) - 1.0)), m = v - c;
  double r = 0, g = 0, b = 0;
  if (h < 60) {
    r = c;
    g = x;
  } else if (h < 120) {
    r = x;
    g = c;
  } else if (h < 180) {
    g = c;
    b = x;
  } else if (h < 240) {
    g = x;
    b = c;
  } else if (h < 300) {
    r = x;
    b = c;
  } else {
    r = c;
    b = x;
  }
  auto q = [&](double z) { return static_cast<std::uint8_t>(std::lround((z + m) * 255.0)); };
  return {q(r), q(g), q(b), 255};
}

}  // namespace

Rgba robot_colour(int index) {
  constexpr int n = static_cast<int>(std::size(kPalette));
  if (index < n) return kPalette[index];
  // Beyond the palette: hues spread by the golden angle, away from the field's green.
  const double h = std::fmod(200.0 + 137.508 * (index - n), 360.0);
  return hsv(h > 80.0 && h < 160.0 ? h + 80.0 : h, 0.7, 0.95);
}

}  // namespace wmsim::replay
