#pragma once
// Simulation bookkeeping, not the controller's collision code: the distance between the robot's
// true outline and the nearest obstacle piece or opponent (0 when they touch or overlap). The
// loop ends a simulated run as a collision when it reaches 0.

#include "nav/collision/world.hpp"
#include "nav/geometry/vec2.hpp"
#include "nav/run/opponents.hpp"

namespace nav::run {

/// `world` gives the outline and the pieces (the exact world, no margin); pieces farther than
/// 300 mm from the outline's box are skipped. No allocation.
double true_clearance_mm(const collision::CollisionWorld& world, const geometry::Pose& pose,
                         const OpponentDiscs& opponents);

}  // namespace nav::run
