#pragma once
#include <algorithm>
#include <cmath>

namespace shearlab::engine {

// PFC-style wall servo (physics reference section 3): v = G (F_target - F_measured) with
// G = alpha / (K_c dt), K_c the sum of the stiffnesses of the wall's contacts, so that one
// step closes a fraction alpha of the force error; the speed is capped.
struct WallServo {
  double alpha = 0.5;      // fraction of the error closed per step, (0, 1)
  double max_speed = 0.0;  // [m/s], > 0

  // Velocity along the servo's axis. `force_error` = F_target - F_measured [N];
  // with no contacts (K_c = 0) the wall moves at the capped speed toward its target, and
  // stays where it is when there is no error (a shear servo to zero force on a plate that
  // touches nothing: copysign would send it along +x at the cap, tilting the side walls).
  double velocity(double force_error, double contact_stiffness, double dt) const {
    if (force_error == 0.0) return 0.0;
    const double v = contact_stiffness > 0 ? alpha * force_error / (contact_stiffness * dt)
                                           : std::copysign(max_speed, force_error);
    return std::clamp(v, -max_speed, max_speed);
  }
};

}  // namespace shearlab::engine
