#include <fmt/format.h>

#include "engine/vet/stages.hpp"

namespace olp::vet {

using collision::Body;
using collision::BodyKind;

VetContext::VetContext(const Cell& cell_, const Program& program_, const VetSettings& settings_,
                       const Motion& motion_, const collision::CollisionModel& bodies_,
                       const ExpectedContact& expected_)
    : cell(cell_),
      program(program_),
      settings(settings_),
      checks(settings_.checks),
      robot(cell_.robots.front()),
      model(robot.model),
      motion(motion_),
      path(motion_.path()),
      bodies(bodies_),
      expected(expected_),
      bounds(robot.model),
      accuracy(settings_.checks.tolerance * settings_.accuracy_fraction),
      collision_depth(settings_.checks.tolerance - accuracy) {
  link_attach_.resize(static_cast<size_t>(bodies.size()));
  for (int i = 0; i < bodies.size(); ++i) {
    if (!isMovingLink(i)) continue;
    const LinkGeometry& g = bodies.link(i);
    if (g.slide > 0) finger_left = i;
    if (g.slide < 0) finger_right = i;
    link_attach_[static_cast<size_t>(i)] =
        bounds.attach(g.frame, bounds.linkRadius(g, bodies.body(i).geometry.localBounds()), g.slide);
  }
}

bool VetContext::isRobotLink(int i) const { return bodies.body(i).kind == BodyKind::RobotLink; }

bool VetContext::isMovingLink(int i) const {
  const Body& b = bodies.body(i);
  return b.kind == BodyKind::RobotLink && b.robot == 0 && !b.is_static;
}

const Attachment& VetContext::linkAttachment(int i) const {
  return link_attach_[static_cast<size_t>(i)];
}

int VetContext::segmentAt(double t) const {
  const PathSegment* s = path.segmentAt(t);
  return s ? s->index : 0;
}

std::string VetContext::segmentText(int seg) const {
  for (const PathSegment& s : path.segments())
    if (s.index == seg)
      return fmt::format("segment {} (points {} -> {})", s.index, s.from_point, s.to_point);
  return "at the start";
}

std::string VetContext::label(int i, double t) const {
  const Body& b = bodies.body(i);
  if (b.kind == BodyKind::Object) {
    for (const Hold& h : motion.holds())
      if (h.object == b.object && t >= h.t_grasp && t < h.t_release) return b.name + " (held)";
  }
  return b.name;
}

int VetContext::pointNumber(int index) const {
  return program.points[static_cast<size_t>(index)].number;
}

}  // namespace olp::vet
