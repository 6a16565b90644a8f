#pragma once
// The computed views: the collision check of one arc (paper Fig. 1) and the wheel-speed samples
// of one controller cycle (Figs. 2-3). Internal to nav::render.

#include <cairo.h>

#include <string>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/motion.hpp"
#include "nav/geometry/box.hpp"
#include "nav/map/bundle.hpp"
#include "nav/render/render.hpp"

namespace nav::render {

/// The three-step check of the arc that --wheels gives at --pose, with what each step keeps.
struct CollisionProbe {
  collision::Motion motion;
  double max_progress = 0.0;
  collision::CollisionResult result;
  std::vector<geometry::Vec2> fulcrum_path;  ///< sampled up to max_progress
  std::vector<int> kept_boxes;               ///< step 1: ShapeGeometry::pieces indices
  struct Crossed {
    int piece = 0;    ///< ShapeGeometry::pieces index
    int element = 0;  ///< index into its elements
  };
  std::vector<Crossed> crossed;  ///< step 2: elements the fulcrum's path crosses
  geometry::Box swept;           ///< the robot outline over the motion up to the contact
};

CollisionProbe probe_collision(const map::Bundle& bundle, const RenderOptions& options);

/// The picture size of the samples view.
struct SamplesLayout {
  int width_px = 0, height_px = 0;
  double ui = 1.0;
  int cols = 1, rows = 1;
  double panel_w_px = 0.0, panel_h_px = 0.0;
};
SamplesLayout samples_layout(const RenderOptions& options);
/// Runs the controller cycle for every sampler asked and draws the panels.
void draw_samples_view(cairo_t* cr, const map::Bundle& bundle, const RenderOptions& options,
                       const SamplesLayout& layout, RenderInfo* info);
/// The samplers the options ask for (checked: nav::Error for an unknown name).
std::vector<std::string> samplers_of(const RenderOptions& options);

}  // namespace nav::render
