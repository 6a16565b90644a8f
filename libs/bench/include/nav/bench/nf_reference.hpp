#pragma once
// The textbook navigation function nav-bench compares the fast-marching NF with: Dijkstra on
// the 8-connected grid of free cells (steps h and h·sqrt(2)), binary heap. It is what a team
// writes first; its distances run up to ~8 % long off the 45° directions (metrication error),
// which is why nav::planning solves the eikonal equation instead.

#include <vector>

#include "nav/geometry/vec2.hpp"
#include "nav/planning/nav_function.hpp"

namespace nav::bench {

/// Distance (mm) from every cell centre of `mask` to `goal`, +inf where unreachable; the free
/// cells of the goal cell's 3 x 3 neighbourhood start at their straight distance to the goal.
/// Row-major like NavGrid::values.
std::vector<float> dijkstra8_nav_function(const planning::FreeMask& mask, geometry::Vec2 goal);

}  // namespace nav::bench
