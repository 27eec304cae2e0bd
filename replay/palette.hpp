#pragma once
// The colours a recorded run is shown in, by the replay (render/) and the MCAP export alike: one
// per robot, the ball's, the opponents'. 8-bit straight (non-premultiplied) RGBA.

#include <cstdint>

namespace wmsim::replay {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;

  friend constexpr bool operator==(const Rgba&, const Rgba&) = default;
  // The same colour with its alpha scaled by f in [0, 1].
  constexpr Rgba faded(double f) const {
    const double x = f <= 0.0 ? 0.0 : (f >= 1.0 ? 1.0 : f);
    return {r, g, b, static_cast<std::uint8_t>(a * x + 0.5)};
  }
};

inline constexpr Rgba kBallColour{255, 140, 0, 255};
// The opponents' bodies: charcoal, apart from every team colour, the ball and the field.
inline constexpr Rgba kOpponentColour{40, 42, 52, 255};

// One colour per robot, in team order.
Rgba robot_colour(int index);

}  // namespace wmsim::replay
