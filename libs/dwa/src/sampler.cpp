#include "nav/dwa/sampler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "nav/collision/motion.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::dwa {

const char* to_string(SamplerKind kind) {
  switch (kind) {
    case SamplerKind::grid:
      return "grid";
    case SamplerKind::radial:
      return "radial";
    case SamplerKind::stochastic_grid:
      return "stochastic-grid";
    case SamplerKind::stochastic_radial:
      return "stochastic-radial";
  }
  return "?";
}

std::optional<SamplerKind> parse_sampler_kind(std::string_view name) {
  for (SamplerKind k : {SamplerKind::grid, SamplerKind::radial, SamplerKind::stochastic_grid,
                        SamplerKind::stochastic_radial}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Window coordinates normalised to the unit square: rays from the origin of wheel-speed space
// stay rays (through the origin's image) under this affine map, and the lattice is uniform.
struct UnitWindow {
  double l0, sl, r0, sr;
  explicit UnitWindow(const DynamicWindow& w)
      : l0(w.left_min_mm_s),
        sl(w.left_span_mm_s()),
        r0(w.right_min_mm_s),
        sr(w.right_span_mm_s()) {}
  WheelSpeeds speeds(double u, double v) const { return {l0 + u * sl, r0 + v * sr}; }
  // The origin (0, 0) of wheel-speed space in unit coordinates; a zero span maps it to 0.
  geometry::Vec2 origin() const { return {sl > 0 ? -l0 / sl : 0.0, sr > 0 ? -r0 / sr : 0.0}; }
};

bool over_budget(const Budget& budget, int checks) {
  if (checks >= budget.max_checks) return true;
  if (budget.deadline != std::chrono::steady_clock::time_point::max() &&
      std::chrono::steady_clock::now() >= budget.deadline) {
    return true;
  }
  return false;
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double unit_double(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// Point at perimeter parameter t in [0, 4): the square's sides in turn, counter-clockwise from
// (0, 0), with their outward normals.
geometry::Vec2 perimeter_point(double t, geometry::Vec2& outward) {
  const int side = std::min(3, static_cast<int>(t));
  const double f = t - side;
  switch (side) {
    case 0:
      outward = {0, -1};
      return {f, 0.0};
    case 1:
      outward = {1, 0};
      return {1.0, f};
    case 2:
      outward = {0, 1};
      return {1.0 - f, 1.0};
    default:
      outward = {-1, 0};
      return {0.0, 1.0 - f};
  }
}

bool reverse(WheelSpeeds v) { return v.left_mm_s + v.right_mm_s < 0.0; }

bool has_discs(const SamplingContext& ctx) {
  return ctx.disc_check != nullptr && !ctx.discs.empty();
}

constexpr int kCircleSteps = 8;

// Each disc's constants for one sampling (circle_clear_fast), and the start heading's sine and
// cosine: every motion of a sampling starts from the context's pose.
struct DiscScreen {
  static constexpr int kCapacity = collision::MovingDiscCheck::kMaxDiscs;
  struct Disc {
    collision::MovingDisc moving;  ///< the disc as given (its radius unused: contact_mm)
    double speed_mm_s = 0.0;
    double contact_mm = 0.0;       ///< robot radius + disc radius: closer touches
    geometry::Vec2 from_start_mm;  ///< the robot's start minus the disc's centre at time 0
    double nearest_s = 0.0;        ///< when the disc's line passes closest to the start
    /// The start's squared distance to the disc's centre between t0_s and t1_s (either order;
    /// within rounding: a bound, not one of the reference's comparisons).
    double min_distance2(double t0_s, double t1_s) const {
      const double a = std::min(t0_s, moving.moving_for_s), b = std::min(t1_s, moving.moving_for_s);
      const double t = std::clamp(nearest_s, std::min(a, b), std::max(a, b));
      return geometry::norm2(from_start_mm - moving.velocity_mm_s * t);
    }
    geometry::Vec2 at(double t_s) const { return moving.at(t_s); }
  };
  std::array<Disc, kCapacity> discs{};
  int count = 0;
  geometry::Vec2 heading;
  bool fast = false;  ///< circle_clear_fast; else the reference (fast_paths off, too many discs)
};

DiscScreen make_disc_screen(const SamplingContext& ctx, const SamplerConfig& config) {
  DiscScreen screen;
  if (!has_discs(ctx) || !config.fast_paths ||
      ctx.discs.size() > static_cast<std::size_t>(DiscScreen::kCapacity)) {
    return screen;
  }
  const double robot_r = ctx.disc_check->robot_world().robot_radius_mm;
  for (const collision::MovingDisc& d : ctx.discs) {
    DiscScreen::Disc& x = screen.discs[static_cast<std::size_t>(screen.count++)];
    x.moving = d;
    x.speed_mm_s = geometry::norm(d.velocity_mm_s);
    x.contact_mm = robot_r + d.radius_mm;
    x.from_start_mm = ctx.pose.position() - d.center_mm;
    const double v2 = geometry::norm2(d.velocity_mm_s);
    x.nearest_s = v2 > 0.0 ? geometry::dot(x.from_start_mm, d.velocity_mm_s) / v2 : 0.0;
  }
  screen.heading = {std::cos(ctx.pose.theta_rad), std::sin(ctx.pose.theta_rad)};
  screen.fast = true;
  return screen;
}

// The robot's circumcircle (about the fulcrum) against each disc: while the robot moves, at
// kCircleSteps + 1 instants with what both cover in half a step as slack; once it stands, its
// distance to the segment the disc's centre sweeps over the rest of the horizon. Clear here means
// clear of the discs (the outline is inside the circle). Conservative and cheap; the exact check
// decides when it is not clear. The plain form: SamplerConfig::fast_paths = false, and the
// reference circle_clear_fast is tested against (tests/unit/test_dwa.cpp).
bool circle_clear_reference(const SamplingContext& ctx, const collision::Motion& motion,
                            const collision::MotionTiming& timing, double max_progress) {
  const double robot_r = ctx.disc_check->robot_world().robot_radius_mm;
  const bool moves = motion.kind != collision::Motion::Kind::turn_in_place &&
                     motion.kind != collision::Motion::Kind::stationary && timing.speed > 0.0;
  // The fulcrum stops at t_stop (braking) and stays there.
  const double t_stop = !moves ? 0.0
                               : std::min(timing.horizon_s, timing.deceleration > 0.0
                                                                ? timing.speed / timing.deceleration
                                                                : max_progress / timing.speed);
  const geometry::Vec2 heading{std::cos(motion.start.theta_rad), std::sin(motion.start.theta_rad)};
  if (moves) {
    const double dt = t_stop / kCircleSteps;
    for (int k = 0; k <= kCircleSteps; ++k) {
      const double t = dt * k;
      const geometry::Vec2 p =
          collision::pose_after(motion, timing.progress_at(t, max_progress), heading).position();
      for (const collision::MovingDisc& d : ctx.discs) {
        const double slack = 0.5 * dt * (timing.speed + geometry::norm(d.velocity_mm_s));
        if (geometry::norm(p - d.at(t)) < robot_r + d.radius_mm + slack) {
          return false;
        }
      }
    }
  }
  const geometry::Vec2 rest =
      moves ? collision::pose_after(motion, timing.progress_at(t_stop, max_progress), heading)
                  .position()
            : motion.start.position();
  for (const collision::MovingDisc& d : ctx.discs) {
    const geometry::Vec2 from = d.at(t_stop);
    const geometry::Vec2 to = d.at(timing.horizon_s);
    if (geometry::distance_to_segment(rest, from, to) < robot_r + d.radius_mm) return false;
  }
  return true;
}

// |p - q| < r as norm(p - q) < r decides it (hypot, the reference's arithmetic), from the squared
// distance: hypot only where the two could round differently (within 1e-9 of r).
bool closer_than(geometry::Vec2 p, geometry::Vec2 q, double r) {
  const double d2 = geometry::norm2(p - q), r2 = r * r;
  if (d2 < r2 * (1.0 - 1e-9)) return true;
  if (d2 > r2 * (1.0 + 1e-9)) return false;
  return geometry::norm(p - q) < r;
}

// The point of segment ab nearest p, as geometry::distance_to_segment finds it.
geometry::Vec2 nearest_on_segment(geometry::Vec2 p, geometry::Vec2 a, geometry::Vec2 b) {
  const geometry::Vec2 ab = b - a;
  const double len2 = geometry::norm2(ab);
  double t = len2 > 0 ? geometry::dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return a + ab * t;
}

// circle_clear_reference's answer, cheaper. The same instants and comparisons (closer_than),
// with the heading's sine and cosine and each disc's speed and contact distance once per
// sampling (DiscScreen). Refused if any comparison refuses, so the order is free: the stop
// first (one pose), then the instants of the motion. What the fulcrum can reach skips the rest:
// it stays within the progress made of where it starts (a chord is no longer than its arc), so
// a disc whose centre stays farther than that plus the contact distance (plus the slack while
// moving, and 1e-6 mm for rounding) cannot be closer than the contact distance there: a disc
// whose segment over [0, t_stop] is that far needs no instant at all. At an instant the same
// holds from each point the fulcrum is known at (the start, the stop, the middle instant) with
// the progress between: the robot's pose is computed only where none of them clears the disc.
bool circle_clear_fast(const DiscScreen& screen, const collision::Motion& motion,
                       const collision::MotionTiming& timing, double max_progress) {
  constexpr double kRoundingMm = 1e-6;
  const bool moves = motion.kind != collision::Motion::Kind::turn_in_place &&
                     motion.kind != collision::Motion::Kind::stationary && timing.speed > 0.0;
  const double t_stop = !moves ? 0.0
                               : std::min(timing.horizon_s, timing.deceleration > 0.0
                                                                ? timing.speed / timing.deceleration
                                                                : max_progress / timing.speed);
  const geometry::Vec2 start = motion.start.position();
  const double reach_mm = moves ? max_progress + kRoundingMm : kRoundingMm;
  // Standing: the rest of the horizon from where the braking stops the robot.
  bool rest_known = !moves;
  geometry::Vec2 rest = start;
  for (int i = 0; i < screen.count; ++i) {
    const DiscScreen::Disc& d = screen.discs[static_cast<std::size_t>(i)];
    const double clear_mm = d.contact_mm + reach_mm;
    if (d.min_distance2(t_stop, timing.horizon_s) >= clear_mm * clear_mm) continue;
    const geometry::Vec2 from = d.at(t_stop);
    const geometry::Vec2 to = d.at(timing.horizon_s);
    if (!rest_known) {
      rest = collision::pose_after(motion, timing.progress_at(t_stop, max_progress), screen.heading)
                 .position();
      rest_known = true;
    }
    if (closer_than(rest, nearest_on_segment(rest, from, to), d.contact_mm)) return false;
  }
  if (!moves) return true;
  // Moving: the discs that can come near, each with its contact distance plus slack.
  const double dt = t_stop / kCircleSteps;
  // (Left uninitialised, like x and the poses below: written before they are read.)
  std::array<int, DiscScreen::kCapacity> near;
  std::array<double, DiscScreen::kCapacity> limit;
  int n_near = 0;
  for (int i = 0; i < screen.count; ++i) {
    const DiscScreen::Disc& d = screen.discs[static_cast<std::size_t>(i)];
    const double r = d.contact_mm + 0.5 * dt * (timing.speed + d.speed_mm_s);
    const double clear_mm = r + reach_mm;
    if (d.min_distance2(0.0, t_stop) >= clear_mm * clear_mm) continue;
    near[static_cast<std::size_t>(n_near)] = i;
    limit[static_cast<std::size_t>(n_near++)] = r;
  }
  if (n_near == 0) return true;
  // Where a comparison needs the fulcrum at instant k, its pose (cached). Three points it is
  // known at bound the rest: the start, the stop and the middle instant; it is within
  // |x_k - x_a| of each (the progress between, a chord is no longer than its arc).
  std::array<double, kCircleSteps + 1> x;
  for (int k = 0; k <= kCircleSteps; ++k)
    x[static_cast<std::size_t>(k)] = timing.progress_at(dt * k, max_progress);
  std::array<double, kCircleSteps + 1> pos_x, pos_y;
  unsigned have = 0;
  const auto at = [&](int k) {
    const std::size_t u = static_cast<std::size_t>(k);
    if ((have & (1u << k)) == 0) {
      const geometry::Pose p = collision::pose_after(motion, x[u], screen.heading);
      pos_x[u] = p.x_mm;
      pos_y[u] = p.y_mm;
      have |= 1u << k;
    }
    return geometry::Vec2{pos_x[u], pos_y[u]};
  };
  constexpr int kMid = kCircleSteps / 2;
  const double x_rest = timing.progress_at(t_stop, max_progress);
  for (int k = 0; k <= kCircleSteps; ++k) {
    const double t = dt * k;
    const double xk = x[static_cast<std::size_t>(k)];
    for (int j = 0; j < n_near; ++j) {
      const DiscScreen::Disc& d = screen.discs[static_cast<std::size_t>(near[j])];
      const double r = limit[static_cast<std::size_t>(j)];
      const geometry::Vec2 c = d.at(t);
      const auto farther = [&](geometry::Vec2 a, double gap_mm) {
        const double m = r + gap_mm + kRoundingMm;
        return geometry::norm2(c - a) >= m * m;
      };
      if (farther(start, xk)) continue;
      if (!rest_known) {
        rest = collision::pose_after(motion, x_rest, screen.heading).position();
        rest_known = true;
      }
      if (farther(rest, std::abs(x_rest - xk))) continue;
      if (k != kMid && farther(at(kMid), std::abs(x[kMid] - xk))) continue;
      if (closer_than(at(k), c, r)) return false;
    }
  }
  return true;
}

bool circle_clear(const SamplingContext& ctx, const DiscScreen& screen,
                  const collision::Motion& motion, const collision::MotionTiming& timing,
                  double max_progress) {
  return screen.fast ? circle_clear_fast(screen, motion, timing, max_progress)
                     : circle_clear_reference(ctx, motion, timing, max_progress);
}

// The moving discs against the sample's braking motion: from its speed now, braking at the
// rate that stops it at the required progress (the window's one cycle at speed and braking
// after, folded into one law), then standing for disc_dwell_s. A contact anywhere on that makes
// the sample inadmissible; the free progress becomes the contact's. The circle test clears most
// samples; the exact check (collision::MovingDiscCheck) runs at most disc_exact_budget times a
// cycle, and a sample it cannot look at is not admissible.
void check_discs(const SamplingContext& ctx, const DiscScreen& screen,
                 const collision::Motion& motion, double rate, Sample& s) {
  const double speed = std::abs(rate);
  if (!(speed > 0.0) || !(s.required_progress > 0.0)) return;
  collision::MotionTiming timing;
  timing.speed = speed;
  timing.deceleration = speed * speed / (2.0 * s.required_progress);
  timing.horizon_s = 2.0 * s.required_progress / speed + ctx.disc_dwell_s;
  if (circle_clear(ctx, screen, motion, timing, s.required_progress)) return;
  s.disc_blocked = true;  // until the exact check clears it
  if (ctx.disc_exact_budget == nullptr || *ctx.disc_exact_budget <= 0) {
    s.admissible = false;
    return;
  }
  --*ctx.disc_exact_budget;
  // 4 slices of 12-gons: a quarter of the cost of the default 8 x 16 for 3 % larger discs
  // (docs/collision.md, "Moving discs").
  collision::MovingDiscOptions options;
  options.time_slices = 4;
  options.polygon_sides = 12;
  const collision::CollisionResult r =
      ctx.disc_check->free_distance(motion, s.required_progress, timing, ctx.discs, options);
  switch (r.status) {
    case collision::CollisionStatus::free:
    case collision::CollisionStatus::stationary:
      s.disc_blocked = false;
      return;
    case collision::CollisionStatus::contact:
      s.free_progress = std::min(s.free_progress, r.progress);
      s.admissible = false;
      return;
    default:
      s.free_progress = 0.0;
      s.admissible = false;
      s.disc_blocked = false;
      return;
  }
}

// Standing where the robot is for disc_dwell_s: clear of every tracked robot's predicted way?
// (The walls do not move.)
bool standing_clear(const SamplingContext& ctx, const DiscScreen& screen) {
  if (!has_discs(ctx)) return true;
  collision::MotionTiming standing;
  standing.horizon_s = ctx.disc_dwell_s;
  const collision::Motion still =
      collision::motion_from_wheel_speeds(ctx.pose, 0.0, 0.0, ctx.wheel_base_mm);
  return standing.horizon_s <= 0.0 || circle_clear(ctx, screen, still, standing, 0.0);
}

// Inside the margin (the margin outline overlaps at the start): the progress along `motion`
// up to which the real outline comes no nearer an obstacle than it is now, looked at
// kClosingInChecks times up to the sample's required progress. Only what the robot needs this
// cycle is looked at: slower samples of the same ray need less of the same arc.
constexpr int kClosingInChecks = 4;
constexpr double kClosingInSlack_mm = 1e-6;  // rounding, and sliding along an edge
double closing_in_progress(const SamplingContext& ctx, const collision::Motion& motion,
                           const Sample& s) {
  const double c0 = ctx.exact_clearance_mm;
  if (c0 <= 0.0) return kInf;  // the real outline overlaps: the overlap test decides alone
  double ok = 0.0;
  for (int k = 1; k <= kClosingInChecks; ++k) {
    const double at = s.required_progress * k / kClosingInChecks;
    const double c = collision::footprint_clearance_mm(
        *ctx.exact_world, collision::pose_after(motion, at), kClosingInUpTo_mm);
    if (c < c0 - kClosingInSlack_mm) return ok;
    ok = at;
  }
  return kInf;
}

// check_sample with the sampling's disc constants.
Sample checked_sample(const SamplingContext& ctx, const DiscScreen& screen, WheelSpeeds speeds,
                      const SamplerConfig& config) {
  Sample s;
  s.speeds = speeds;
  s.own_check = true;
  const collision::Motion motion = collision::motion_from_wheel_speeds(
      ctx.pose, speeds.left_mm_s, speeds.right_mm_s, ctx.wheel_base_mm);
  if (motion.kind == collision::Motion::Kind::stationary) {
    // Checked against the discs like the stop sample: a lattice point at (0, 0) went through
    // unchecked, and an evading robot (soak seed 2, run 795) stood on it, the one admissible
    // sample, while an opponent that never gives way drove into it.
    s.admissible = standing_clear(ctx, screen);
    s.disc_blocked = !s.admissible;
    s.free_progress = kInf;
    return s;
  }
  const double rate =
      collision::progress_per_s(speeds.left_mm_s, speeds.right_mm_s, ctx.wheel_base_mm);
  s.required_progress = required_progress(speeds, rate, ctx.cycle_s, ctx.max_accel_mm_s2);
  const double lookahead = motion.kind == collision::Motion::Kind::turn_in_place
                               ? config.lookahead_rad
                               : config.lookahead_mm;
  collision::QueryOptions options;
  options.moving = ctx.moving;
  options.fast_filters = config.fast_paths;
  const collision::CollisionResult r = collision::free_distance_along(
      *ctx.world, motion, std::max(s.required_progress, lookahead), options);
  switch (r.status) {
    case collision::CollisionStatus::free:
    case collision::CollisionStatus::contact:
      s.free_progress = r.progress;
      if (r.start_overlap && ctx.exact_world != nullptr) {
        s.free_progress = std::min(s.free_progress, closing_in_progress(ctx, motion, s));
      }
      s.admissible = s.free_progress >= s.required_progress;
      break;
    default:  // overlap deepened, invalid: never admissible
      s.free_progress = 0.0;
      s.admissible = false;
      break;
  }
  if (s.admissible && has_discs(ctx)) check_discs(ctx, screen, motion, rate, s);
  return s;
}

// One ray: the check at its far end b, then every lattice step back towards the origin while
// inside the window. Returns false when the sample buffer filled up.
bool sample_ray(const SamplingContext& ctx, const DiscScreen& screen, const SamplerConfig& config,
                const UnitWindow& unit, geometry::Vec2 origin, geometry::Vec2 b, int ray,
                SampleStats& stats, SampleSet& out) {
  const WheelSpeeds far = unit.speeds(b.x, b.y);
  if (ctx.window.no_reverse && reverse(far)) return true;
  if (out.full()) return false;
  const Sample head = checked_sample(ctx, screen, far, config);
  ++stats.checks;
  ++stats.rays;
  const geometry::Vec2 d = b - origin;
  const double step_unit = 1.0 / std::max(1, config.resolution - 1);
  const double dt = step_unit / std::max(std::abs(d.x), std::abs(d.y));  // lattice spacing in t
  const double rate_far =
      collision::progress_per_s(far.left_mm_s, far.right_mm_s, ctx.wheel_base_mm);
  // One arc for the whole ray (the wheel-speed ratio is the ray's): only its timing varies.
  const collision::Motion ray_motion =
      has_discs(ctx) ? collision::motion_from_wheel_speeds(ctx.pose, far.left_mm_s, far.right_mm_s,
                                                           ctx.wheel_base_mm)
                     : collision::Motion{};
  for (double t = 1.0; t > 1e-12; t -= dt) {
    const geometry::Vec2 p = origin + d * t;
    constexpr double eps = 1e-12;
    if (p.x < -eps || p.x > 1 + eps || p.y < -eps || p.y > 1 + eps) break;  // left the window
    if (out.full()) {
      stats.cut_by_capacity = true;
      return false;
    }
    Sample s = head;
    s.ray = ray;
    if (t < 1.0) {
      s.speeds = unit.speeds(p.x, p.y);
      // Same arc, slower: the free progress found at the far end holds for the whole ray.
      s.required_progress =
          required_progress(s.speeds, rate_far * t, ctx.cycle_s, ctx.max_accel_mm_s2);
      s.admissible = s.required_progress <= head.free_progress;
      s.own_check = false;
      s.disc_blocked = false;
      // The walls are the same along the ray, the discs are not: slower, the robot meets
      // them elsewhere.
      if (s.admissible && has_discs(ctx)) check_discs(ctx, screen, ray_motion, rate_far * t, s);
    }
    out.push(s);
    ++stats.examined;
    stats.admissible += s.admissible;
  }
  return true;
}

void add_stop_sample(const SamplingContext& ctx, const DiscScreen& screen, const UnitWindow& unit,
                     SampleStats& stats, SampleSet& out) {
  // Standing still is admissible when the window reaches it (the walls do not move), unless a
  // tracked robot's predicted way reaches the robot within the dwell: then stepping aside ranks.
  const geometry::Vec2 o = unit.origin();
  if (o.x < 0 || o.x > 1 || o.y < 0 || o.y > 1 || out.full()) return;
  Sample s;
  s.speeds = {0.0, 0.0};
  s.admissible = standing_clear(ctx, screen);
  s.disc_blocked = !s.admissible;
  s.own_check = false;
  s.free_progress = kInf;
  out.push(s);
  ++stats.examined;
  stats.admissible += s.admissible;
}

// One sample with its own collision check (grid samplers); false when the budget or the buffer
// ends the sampling. Reversing samples are skipped under no_reverse.
bool add_checked(const SamplingContext& ctx, const DiscScreen& screen, const SamplerConfig& config,
                 const Budget& budget, WheelSpeeds v, SampleStats& stats, SampleSet& out) {
  if (ctx.window.no_reverse && reverse(v)) return true;
  if (over_budget(budget, stats.checks)) {
    stats.cut_by_budget = true;
    return false;
  }
  if (out.full()) {
    stats.cut_by_capacity = true;
    return false;
  }
  const Sample& s = out.push(checked_sample(ctx, screen, v, config));
  ++stats.checks;
  ++stats.examined;
  stats.admissible += s.admissible;
  return true;
}

void sample_grid(const SamplingContext& ctx, const DiscScreen& screen, const SamplerConfig& config,
                 const Budget& budget, SampleStats& stats, SampleSet& out) {
  const UnitWindow unit(ctx.window);
  const int n = std::max(2, config.resolution);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const WheelSpeeds v =
          unit.speeds(static_cast<double>(i) / (n - 1), static_cast<double>(j) / (n - 1));
      if (!add_checked(ctx, screen, config, budget, v, stats, out)) return;
    }
  }
}

void sample_stochastic_grid(const SamplingContext& ctx, const DiscScreen& screen,
                            const SamplerConfig& config, const Budget& budget, SampleStats& stats,
                            SampleSet& out) {
  // R2 sequence (Roberts 2018): the additive recurrence with the plastic number, shifted by a
  // seeded offset (Cranley-Patterson rotation) keeps its low discrepancy for every prefix.
  constexpr double g = 1.32471795724474602596;
  constexpr double a1 = 1.0 / g, a2 = 1.0 / (g * g);
  const std::uint64_t h = splitmix64(config.seed ^ splitmix64(ctx.cycle_index));
  const double o1 = unit_double(h), o2 = unit_double(splitmix64(h));
  const UnitWindow unit(ctx.window);
  const int n = std::max(2, config.resolution);
  const int total = n * n;
  for (int k = 0; k < total; ++k) {
    const double u = std::fmod(o1 + a1 * k, 1.0), v = std::fmod(o2 + a2 * k, 1.0);
    const WheelSpeeds s = unit.speeds(u, v);
    if (!add_checked(ctx, screen, config, budget, s, stats, out)) return;
  }
}

// Perimeter points whose ray from the origin leaves the window there (the far sides).
bool far_side(geometry::Vec2 b, geometry::Vec2 outward, geometry::Vec2 origin) {
  return geometry::dot(outward, b - origin) > 1e-12;
}

void sample_radial(const SamplingContext& ctx, const DiscScreen& screen,
                   const SamplerConfig& config, const Budget& budget, bool stochastic,
                   SampleStats& stats, SampleSet& out) {
  const UnitWindow unit(ctx.window);
  const geometry::Vec2 origin = unit.origin();
  add_stop_sample(ctx, screen, unit, stats, out);
  const int per_side = std::max(1, config.resolution - 1);
  const int points = 4 * per_side;  // perimeter lattice, each corner once
  double offset = 0.0;
  if (stochastic) {
    offset = unit_double(splitmix64(config.seed ^ splitmix64(ctx.cycle_index)));
  }
  constexpr double inv_phi = 0.6180339887498949;
  for (int k = 0; k < points; ++k) {
    const double t = stochastic ? 4.0 * std::fmod(offset + inv_phi * k, 1.0)
                                : 4.0 * static_cast<double>(k) / points;
    geometry::Vec2 outward;
    const geometry::Vec2 b = perimeter_point(t, outward);
    // A corner belongs to two sides: it is a far point when either side is far.
    geometry::Vec2 other = outward;
    if (!stochastic && k % per_side == 0) perimeter_point(t == 0 ? 3.999999 : t - 1e-9, other);
    if (!far_side(b, outward, origin) && !far_side(b, other, origin)) continue;
    if (over_budget(budget, stats.checks)) {
      stats.cut_by_budget = true;
      return;
    }
    if (!sample_ray(ctx, screen, config, unit, origin, b, k, stats, out)) return;
  }
}

}  // namespace

std::size_t sample_capacity(const SamplerConfig& config) {
  const std::size_t n = static_cast<std::size_t>(std::max(2, config.resolution));
  // Radial: 4(n-1) rays of at most ~sqrt(2) n samples each (plus the stop); grid: n^2.
  return std::max(n * n, 4 * (n - 1) * (2 * n + 2) + 1);
}

Sample check_sample(const SamplingContext& ctx, WheelSpeeds speeds, const SamplerConfig& config) {
  return checked_sample(ctx, make_disc_screen(ctx, config), speeds, config);
}

SampleStats sample_window(const SamplingContext& context, const SamplerConfig& config,
                          const Budget& budget, SampleSet& out) {
  out.clear();
  SampleStats stats;
  const DiscScreen screen = make_disc_screen(context, config);
  switch (config.kind) {
    case SamplerKind::grid:
      sample_grid(context, screen, config, budget, stats, out);
      break;
    case SamplerKind::stochastic_grid:
      sample_stochastic_grid(context, screen, config, budget, stats, out);
      break;
    case SamplerKind::radial:
      sample_radial(context, screen, config, budget, false, stats, out);
      break;
    case SamplerKind::stochastic_radial:
      sample_radial(context, screen, config, budget, true, stats, out);
      break;
  }
  return stats;
}

}  // namespace nav::dwa
