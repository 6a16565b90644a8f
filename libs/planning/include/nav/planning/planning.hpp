#pragma once
// Umbrella header of nav::planning: tangent graph, shortest paths, navigation-function grids.

#include "nav/planning/artefacts.hpp"
#include "nav/planning/convex_set.hpp"
#include "nav/planning/nav_function.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/planning/tangent_graph.hpp"
