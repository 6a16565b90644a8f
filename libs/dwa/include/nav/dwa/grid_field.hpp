#pragma once
// An NF grid as the controller's navigation field: bilinear reads of the grid
// (planning::nav_value), the grid's cell size as the step the ranking compares over.

#include "nav/dwa/controller.hpp"
#include "nav/map/bundle.hpp"
#include "nav/planning/nav_function.hpp"

namespace nav::dwa {

struct GridField final : NavigationField {
  const map::NavGrid* grid = nullptr;  ///< not owned; must outlive the field's use
  GridField() = default;
  explicit GridField(const map::NavGrid* g) : grid(g) {}
  double value_mm(geometry::Vec2 p) const override { return planning::nav_value(*grid, p); }
  double resolution_mm() const override { return grid->resolution_mm; }
};

}  // namespace nav::dwa
