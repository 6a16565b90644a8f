// The collision check of one arc (paper Fig. 1), drawn from nav::collision's own answer: the
// fulcrum's path, the expanded-piece boxes it enters (step 1), the expanded elements it crosses
// and their source edges or vertices (step 2), the robot at its first contact and the contact
// point (step 3, free_distance_along).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "layers.hpp"
#include "nav/collision/world.hpp"
#include "nav/geometry/polygon.hpp"
#include "views.hpp"

namespace nav::render {

using geometry::Vec2;

namespace {

constexpr double kMaxTravelMm = 4000.0;
constexpr int kPathSteps = 240;

bool segments_meet(Vec2 p, Vec2 q, Vec2 a, Vec2 b) {
  const double d1 = geometry::cross(q - p, a - p), d2 = geometry::cross(q - p, b - p);
  const double d3 = geometry::cross(b - a, p - a), d4 = geometry::cross(b - a, q - a);
  return ((d1 >= 0 && d2 <= 0) || (d1 <= 0 && d2 >= 0)) &&
         ((d3 >= 0 && d4 <= 0) || (d3 <= 0 && d4 >= 0));
}

bool chord_meets_arc(Vec2 p, Vec2 q, const geometry::ExpandedElement& e) {
  const Vec2 d = q - p, f = p - e.center;
  const double a = geometry::dot(d, d), b = 2 * geometry::dot(f, d),
               c = geometry::dot(f, f) - e.radius_mm * e.radius_mm;
  const double disc = b * b - 4 * a * c;
  if (a == 0.0 || disc < 0.0) return false;
  for (double s : {-1.0, 1.0}) {
    const double t = (-b + s * std::sqrt(disc)) / (2 * a);
    if (t < 0.0 || t > 1.0) continue;
    const Vec2 x = p + d * t - e.center;
    if (geometry::cross(e.a - e.center, x) >= 0 && geometry::cross(x, e.b - e.center) >= 0) {
      return true;
    }
  }
  return false;
}

geometry::Polygon outline_at(const map::RobotShape& shape, const geometry::Pose& pose) {
  geometry::Polygon w;
  for (Vec2 v : shape.polygon) w.push_back(geometry::to_world(pose, v));
  return w;
}

}  // namespace

CollisionProbe probe_collision(const map::Bundle& bundle, const RenderOptions& o) {
  CollisionProbe p;
  const collision::CollisionWorld world = collision::make_collision_world(bundle, o.shape);
  p.motion = collision::motion_from_wheel_speeds(
      o.probe_pose, o.wheel_left_mm_s, o.wheel_right_mm_s, bundle.map.robot.wheel_base_mm);
  using Kind = collision::Motion::Kind;
  switch (p.motion.kind) {
    case Kind::stationary:
      p.max_progress = 0.0;
      break;
    case Kind::turn_in_place:
      p.max_progress = 2.0 * std::numbers::pi;
      break;
    case Kind::straight:
      p.max_progress = kMaxTravelMm;
      break;
    case Kind::arc:
      p.max_progress =
          std::min(kMaxTravelMm, 2.0 * std::numbers::pi / std::abs(p.motion.curvature_per_mm));
      break;
  }
  p.result = collision::free_distance_along(world, p.motion, p.max_progress);
  for (int i = 0; i <= kPathSteps; ++i) {
    p.fulcrum_path.push_back(
        collision::pose_after(p.motion, p.max_progress * i / kPathSteps).position());
  }
  const map::ShapeGeometry& shape = *bundle.find_shape(o.shape);
  for (std::size_t k = 0; k < shape.pieces.size(); ++k) {
    const geometry::ExpandedPiece& piece = shape.pieces[k].expanded;
    bool in_box = false;
    for (std::size_t i = 0; i + 1 < p.fulcrum_path.size() && !in_box; ++i) {
      in_box = segment_meets_box(p.fulcrum_path[i], p.fulcrum_path[i + 1], piece.box);
    }
    if (p.fulcrum_path.size() == 1 || p.max_progress == 0.0) {
      in_box = piece.box.contains(p.fulcrum_path.front());
    }
    if (!in_box) continue;
    p.kept_boxes.push_back(static_cast<int>(k));
    for (std::size_t e = 0; e < piece.elements.size(); ++e) {
      const geometry::ExpandedElement& el = piece.elements[e];
      bool hit = false;
      for (std::size_t i = 0; i + 1 < p.fulcrum_path.size() && !hit; ++i) {
        const Vec2 a = p.fulcrum_path[i], b = p.fulcrum_path[i + 1];
        hit = el.kind == geometry::ExpandedElement::Kind::arc ? chord_meets_arc(a, b, el)
                                                              : segments_meet(a, b, el.a, el.b);
      }
      if (hit) p.crossed.push_back({static_cast<int>(k), static_cast<int>(e)});
    }
  }
  const map::RobotShape& robot = *bundle.map.robot.find_shape(o.shape);
  const double upto = p.result.progress;
  for (int i = 0; i <= 16; ++i) {
    p.swept.add(geometry::bounding_box(
        outline_at(robot, collision::pose_after(p.motion, upto * i / 16.0))));
  }
  return p;
}

int draw_arc_check(Canvas& canvas, const Scene& scene, const Style& style) {
  const RenderOptions& o = scene.options;
  if (o.view_kind != ViewKind::collision) {
    scene.out->label = "arc check (--view-kind collision)";
    return 0;
  }
  const CollisionProbe p = probe_collision(scene.bundle, o);
  const map::ShapeGeometry& shape = scene.expanded;
  int n = 0;
  // Step 1: the boxes the fulcrum's path enters.
  const Style kept{rgb(0x3a0ca3), 1.3, rgb(0x3a0ca3, 0.04), {5.0, 3.0}};
  for (int k : p.kept_boxes) {
    canvas.box(shape.pieces[static_cast<std::size_t>(k)].expanded.box, kept);
    ++n;
  }
  // The robot at the start and on the way (faint).
  const Style ghost{rgb(0x7b2cbf, 0.45), 0.8, {}, {}};
  const double upto = p.result.progress;
  for (int i = 0; i < 4; ++i) {
    canvas.polygon(outline_at(scene.robot_shape, collision::pose_after(p.motion, upto * i / 4.0)),
                   ghost);
    ++n;
  }
  // The fulcrum's path: solid up to the contact, dashed beyond.
  const bool turning = p.motion.kind == collision::Motion::Kind::turn_in_place ||
                       p.motion.kind == collision::Motion::Kind::stationary;
  if (!turning) {
    const int cut =
        static_cast<int>(std::floor(kPathSteps * upto / std::max(p.max_progress, 1e-9)));
    const Vec2 at_contact = collision::pose_after(p.motion, upto).position();
    if (upto > 0.0) {
      canvas.begin_path();
      canvas.move_to(p.fulcrum_path.front());
      for (int i = 1; i <= cut; ++i) canvas.line_to(p.fulcrum_path[static_cast<std::size_t>(i)]);
      canvas.line_to(at_contact);
      canvas.paint_path(style);
      ++n;
    }
    if (upto < p.max_progress) {
      canvas.begin_path();
      canvas.move_to(at_contact);
      for (int i = cut + 1; i <= kPathSteps; ++i) {
        canvas.line_to(p.fulcrum_path[static_cast<std::size_t>(i)]);
      }
      Style beyond = style;
      beyond.dash_px = {4.0, 3.0};
      beyond.stroke.a = 0.6;
      canvas.paint_path(beyond);
      ++n;
    }
  }
  // Step 2: the crossed elements, then their source edges (segments) or vertices (arcs).
  const Style crossed{rgb(0xfb8500), 3.2, {}, {}};
  const Style source{rgb(0xd00070), 3.0, rgb(0xd00070), {}};
  for (const CollisionProbe::Crossed& c : p.crossed) {
    const geometry::ExpandedElement& e =
        shape.pieces[static_cast<std::size_t>(c.piece)]
            .expanded.elements[static_cast<std::size_t>(c.element)];
    canvas.begin_path();
    canvas.add_element(e);
    canvas.paint_path(crossed);
    ++n;
  }
  for (const CollisionProbe::Crossed& c : p.crossed) {
    const map::ExpandedPieceRef& ref = shape.pieces[static_cast<std::size_t>(c.piece)];
    const geometry::ExpandedElement& e = ref.expanded.elements[static_cast<std::size_t>(c.element)];
    const geometry::Polygon& piece = scene.bundle.obstacles[static_cast<std::size_t>(ref.obstacle)]
                                         .pieces[static_cast<std::size_t>(ref.piece)];
    const std::size_t i = static_cast<std::size_t>(e.source) % piece.size();
    if (e.kind == geometry::ExpandedElement::Kind::arc) {
      canvas.dot(piece[i], 2.6, {{}, 0.0, source.fill, {}});
    } else {
      Style edge = source;
      edge.fill = {};
      canvas.segment(piece[i], piece[(i + 1) % piece.size()], edge);
    }
    ++n;
  }
  // Step 3: the robot where it first touches, and the contact point.
  const geometry::Pose at = collision::pose_after(p.motion, upto);
  canvas.polygon(outline_at(scene.robot_shape, at), {rgb(0x7b2cbf), 1.8, rgb(0x7b2cbf, 0.22), {}});
  ++n;
  const bool contact = p.result.status == collision::CollisionStatus::contact;
  if (contact) {
    canvas.dot(p.result.contact.point_mm, 5.5, {rgb(0x000000), 1.6, rgb(0xff1a1a), {}});
    ++n;
  }
  const auto count = [](std::size_t k) { return " (" + std::to_string(k) + ")"; };
  scene.out->rows = {
      {"step 1: boxes the path enters" + count(p.kept_boxes.size()), kept, Swatch::area},
      {"step 2: elements it crosses" + count(p.crossed.size()), crossed, Swatch::line},
      {"their source edges, vertices", source, Swatch::line},
      {"robot at first contact", {rgb(0x7b2cbf), 1.8, rgb(0x7b2cbf, 0.22), {}}, Swatch::area},
      {"contact point", {rgb(0x000000), 1.6, rgb(0xff1a1a), {}}, Swatch::dot}};
  if (scene.out->info != nullptr) {
    CollisionViewInfo info;
    info.status = collision::to_string(p.result.status);
    info.contact_kind = collision::to_string(p.result.contact.kind);
    info.progress = p.result.progress;
    info.max_progress = p.max_progress;
    info.contact = contact;
    info.contact_point_mm = p.result.contact.point_mm;
    info.pose_at_contact = at;
    info.obstacle = p.result.contact.obstacle;
    info.piece = p.result.contact.piece;
    info.boxes_kept = static_cast<int>(p.kept_boxes.size());
    info.elements_crossed = static_cast<int>(p.crossed.size());
    scene.out->info->collision = info;
  }
  char label[160];
  if (contact) {
    const std::string what =
        p.result.contact.obstacle >= 0
            ? scene.bundle.obstacles[static_cast<std::size_t>(p.result.contact.obstacle)].name
            : std::string("?");
    std::snprintf(label, sizeof label, "contact with %s after %.0f %s", what.c_str(), upto,
                  turning ? "rad" : "mm");
  } else {
    std::snprintf(label, sizeof label, "%s for %.0f %s", collision::to_string(p.result.status),
                  upto, turning ? "rad" : "mm");
  }
  scene.out->label = label;
  return n;
}

}  // namespace nav::render
