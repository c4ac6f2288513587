// Whether the RV-M1's controller reads a point's PD values back as the point's own
// configuration (docs/rvm1.md, "When the controller would read a point otherwise").

#include <fmt/format.h>

#include <cmath>

#include "engine/core/text.hpp"
#include "robots/rvm1/rvm1.hpp"

namespace olp::rvm1 {

std::string pdAmbiguity(const RobotModel& m, const JointVector& q, const Pose& X_WT) {
  const robots::ControllerPosition c = controllerPosition(m, q, X_WT);
  // The position as the device code writes it, one decimal, back in the base frame {0}.
  auto written = [](double v) { return std::round(v * 10) / 10; };
  const Vec3 p = m.X_C0.inverse() * Vec3(written(c.x), written(c.y), written(c.z));
  const std::string pd =
      fmt::format("the PD values {}, {}, {}, {}, {}", formatFixed(c.x, 1), formatFixed(c.y, 1),
                  formatFixed(c.z, 1), formatFixed(c.pitch, 1), formatFixed(c.roll, 1));
  const double waist = q[0] + m.joints[0].theta_offset;
  const double from_axis = std::hypot(p.x(), p.y());
  if (from_axis <= kPdAxisDistance)
    return fmt::format(
        "the tool point lies {} mm from the waist axis, so {} leave the controller's waist "
        "undetermined (the point's waist is {} deg)",
        formatFixed(from_axis, 1), pd, formatFixed(q[0], 1));
  // The arm's plane holds the waist axis and the tool point: the controller's waist, toward
  // the tool point, is the point's own or turned half a turn from it.
  const double toward = rad2deg(std::atan2(p.y(), p.x()));
  if (std::abs(wrapDeg(toward - waist)) <= 90.0) return {};
  return fmt::format(
      "the tool point lies {} mm behind the waist axis; the controller turns the waist toward "
      "it and reads {} as waist {} deg, not the point's {} deg",
      formatFixed(from_axis, 1), pd, formatFixed(wrapDeg(toward - m.joints[0].theta_offset), 1),
      formatFixed(q[0], 1));
}

}  // namespace olp::rvm1
