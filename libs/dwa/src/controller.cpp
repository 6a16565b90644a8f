#include "nav/dwa/controller.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/motion.hpp"
#include "nav/geometry/kinematics.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::dwa {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

using geometry::wrap_angle;

// atan2 to within 1e-6 rad (a minimax polynomial on [0, 1] and octant folding): the heading
// term ranks samples, it does not steer by itself, and libm's atan2 was a sixth of a cycle.
double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double lo = std::min(ax, ay), hi = std::max(ax, ay);
  if (hi == 0.0) return 0.0;
  const double t = lo / hi, t2 = t * t;
  double r =
      ((((((-0.0040540580 * t2 + 0.0218612288) * t2 - 0.0559098861) * t2 + 0.0964200441) * t2 -
         0.1390853351) *
            t2 +
        0.1994653599) *
           t2 -
       0.3332985605) *
          t2 * t +
      t;
  if (ay > ax) r = 0.5 * std::numbers::pi - r;
  if (x < 0) r = std::numbers::pi - r;
  return y < 0 ? -r : r;
}

bool finite(const geometry::Pose& p) {
  return std::isfinite(p.x_mm) && std::isfinite(p.y_mm) && std::isfinite(p.theta_rad);
}
}  // namespace

const char* to_string(Ranking ranking) {
  switch (ranking) {
    case Ranking::dwa:
      return "dwa";
    case Ranking::gdwa_rhc:
      return "gdwa-rhc";
  }
  return "?";
}

std::optional<Ranking> parse_ranking(std::string_view name) {
  if (name == "dwa") return Ranking::dwa;
  if (name == "gdwa-rhc") return Ranking::gdwa_rhc;
  return std::nullopt;
}

const char* to_string(CycleStatus status) {
  switch (status) {
    case CycleStatus::ok:
      return "ok";
    case CycleStatus::turning_in_place:
      return "turning-in-place";
    case CycleStatus::braking_nothing_admissible:
      return "braking-nothing-admissible";
    case CycleStatus::braking_no_budget:
      return "braking-no-budget";
    case CycleStatus::invalid_input:
      return "invalid-input";
  }
  return "?";
}

std::optional<geometry::Vec2> descent_direction(const NavigationField& field, geometry::Vec2 p) {
  const double h = field.resolution_mm();
  const double gx = field.value_mm({p.x + h, p.y}) - field.value_mm({p.x - h, p.y});
  const double gy = field.value_mm({p.x, p.y + h}) - field.value_mm({p.x, p.y - h});
  if (!std::isfinite(gx) || !std::isfinite(gy)) return std::nullopt;
  const double n = std::hypot(gx, gy);
  if (n <= 1e-12) return std::nullopt;
  return geometry::Vec2{-gx / n, -gy / n};
}

Controller::Controller(const collision::CollisionWorld& world, const RobotLimits& limits,
                       const ControllerParams& params)
    : world_(&world), limits_(limits), params_(params) {
  // Sized for the largest pattern plus the turn-in-place candidates.
  samples_.reserve(sample_capacity(params.sampler) +
                   static_cast<std::size_t>(std::max(2, params.sampler.resolution)) + 1);
  terms_.resize(samples_.capacity());
}

// The discs any sample of this cycle could meet: the fulcrum stays within the window's largest
// required progress of where it is, a disc's centre on the segment it sweeps over the longest
// horizon a sample is checked for (its braking time and the dwell). The others are dropped once
// here instead of being found clear sample by sample.
std::span<const collision::MovingDisc> Controller::relevant_discs(const CycleInput& input) {
  if (input.disc_check == nullptr) return {};
  const double v = limits_.wheels.max_speed_mm_s, a = limits_.wheels.max_accel_mm_s2;
  const double reach_mm = v * (limits_.cycle_s + 0.5 * v / a);
  const double horizon_s = 2.0 * (limits_.cycle_s + 0.5 * v / a) + params_.disc_dwell_s;
  const double robot_r = input.disc_check->robot_world().robot_radius_mm;
  std::size_t n = 0;
  for (const collision::MovingDisc& d : input.discs) {
    if (n == relevant_.size()) break;
    const double gap =
        geometry::distance_to_segment(input.pose.position(), d.center_mm, d.at(horizon_s));
    if (gap < robot_r + d.radius_mm + reach_mm) relevant_[n++] = d;
  }
  return {relevant_.data(), n};
}

CycleResult Controller::cycle(const CycleInput& input) {
  CycleResult result;
  const WheelSpeeds now = input.measured;
  const bool gdwa = params_.ranking == Ranking::gdwa_rhc;
  if (!finite(input.pose) || !std::isfinite(now.left_mm_s) || !std::isfinite(now.right_mm_s) ||
      (gdwa && input.field == nullptr) ||
      (!gdwa && (!std::isfinite(input.target.x) || !std::isfinite(input.target.y)))) {
    samples_.clear();
    result.status = CycleStatus::invalid_input;
    result.command = braking_command(now, limits_.wheels.max_accel_mm_s2, limits_.cycle_s);
    if (!std::isfinite(result.command.left_mm_s) || !std::isfinite(result.command.right_mm_s)) {
      result.command = {0.0, 0.0};
    }
    return result;
  }

  SamplingContext context;
  context.world = world_;
  context.exact_world = exact_world_;
  if (exact_world_ != nullptr) {
    context.exact_clearance_mm =
        collision::footprint_clearance_mm(*exact_world_, input.pose, kClosingInUpTo_mm);
  }
  context.pose = input.pose;
  WheelLimits wheels = limits_.wheels;
  if (input.speed_cap_mm_s < wheels.max_speed_mm_s) {
    // A robot faster than the cap slows down, at most by the acceleration limit; the window
    // keeps half a cycle's change of width (a window of one point has no unit square).
    const double fastest = std::max(std::abs(now.left_mm_s), std::abs(now.right_mm_s));
    const double dv = wheels.max_accel_mm_s2 * limits_.cycle_s;
    wheels.max_speed_mm_s =
        std::min(wheels.max_speed_mm_s, std::max(input.speed_cap_mm_s, fastest - 0.5 * dv));
  }
  context.window = dynamic_window(now, wheels, limits_.cycle_s, params_.no_reverse);
  context.wheel_base_mm = limits_.wheel_base_mm;
  context.cycle_s = limits_.cycle_s;
  context.max_accel_mm_s2 = limits_.wheels.max_accel_mm_s2;
  context.moving = input.moving;
  context.disc_check = input.disc_check;
  context.discs = relevant_discs(input);
  context.disc_dwell_s = params_.disc_dwell_s;
  disc_exact_left_ = params_.max_disc_checks;
  context.disc_exact_budget = &disc_exact_left_;
  context.cycle_index = cycle_index_++;
  result.window = context.window;

  if (params_.max_checks <= 0) {
    samples_.clear();
    result.status = CycleStatus::braking_no_budget;
    result.command = braking_command(now, limits_.wheels.max_accel_mm_s2, limits_.cycle_s);
    return result;
  }

  // Heading error to the path: towards the waypoint (dwa) or down the NF (gdwa-rhc).
  std::optional<geometry::Vec2> desired;
  if (gdwa) {
    desired = descent_direction(*input.field, input.pose.position());
  } else {
    const geometry::Vec2 d = input.target - input.pose.position();
    if (geometry::norm(d) > 1e-9) desired = d / geometry::norm(d);
  }
  if (desired) {
    result.heading_error_rad =
        wrap_angle(std::atan2(desired->y, desired->x) - input.pose.theta_rad);
    if (std::abs(result.heading_error_rad) > params_.turn_first_threshold_rad) {
      const CycleResult turned = turn_first(input, context, result.heading_error_rad, result);
      // No turn on the spot is admissible here (a corner would touch): rank the whole window.
      if (turned.chosen >= 0 || turned.stats.checks == 0) return turned;
    }
  }

  SamplerConfig config = params_.sampler;
  config.lookahead_mm = gdwa ? 0.0 : params_.clearance_lookahead_mm;
  config.fast_paths = params_.fast_paths;
  Budget budget;
  budget.max_checks = params_.max_checks;
  if (params_.time_budget_s > 0) {
    budget.deadline = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(params_.time_budget_s));
  }
  result.stats = sample_window(context, config, budget, samples_);

  if (gdwa) {
    rank_gdwa(input);
  } else {
    rank_dwa(input);
  }
  double best = kInf;
  const auto s = samples_.samples();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].admissible && s[i].score < best) {
      best = s[i].score;
      result.chosen = static_cast<int>(i);
    }
  }
  if (result.chosen < 0) {
    result.status = result.stats.checks == 0 ? CycleStatus::braking_no_budget
                                             : CycleStatus::braking_nothing_admissible;
    result.command = braking_command(now, limits_.wheels.max_accel_mm_s2, limits_.cycle_s);
    return result;
  }
  result.command = s[static_cast<std::size_t>(result.chosen)].speeds;
  result.status = CycleStatus::ok;
  return result;
}

void Controller::rank_dwa(const CycleInput& input) {
  const auto s = samples_.samples();
  const double vmax = limits_.wheels.max_speed_mm_s;
  const double lookahead_mm = params_.clearance_lookahead_mm;
  const double lookahead_rad = params_.sampler.lookahead_rad;
  // Raw terms once per sample into the preallocated scratch, with their ranges over the
  // admissible set.
  Terms lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  // Every sample starts from the same pose: its heading's sine and cosine once per cycle.
  const geometry::Vec2 heading{std::cos(input.pose.theta_rad), std::sin(input.pose.theta_rad)};
  const bool fast = params_.fast_paths;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Sample& x = s[i];
    if (!x.admissible) continue;
    const collision::Motion m = collision::motion_from_wheel_speeds(
        input.pose, x.speeds.left_mm_s, x.speeds.right_mm_s, limits_.wheel_base_mm);
    // Heading where the robot would come to rest after this cycle and braking on the same arc:
    // judged after one cycle only, momentum makes the robot swing past the target direction.
    const geometry::Pose p = fast ? collision::pose_after(m, x.required_progress, heading)
                                  : collision::pose_after(m, x.required_progress);
    const double to_target = fast_atan2(input.target.y - p.y_mm, input.target.x - p.x_mm);
    Terms& t = terms_[i];
    t.heading = 1.0 - std::abs(wrap_angle(to_target - p.theta_rad)) / std::numbers::pi;
    const double look =
        m.kind == collision::Motion::Kind::turn_in_place ? lookahead_rad : lookahead_mm;
    // Standing still goes nowhere: no clearance credit, or it would outrank every slow motion.
    const bool stopped = m.kind == collision::Motion::Kind::stationary;
    t.clearance = stopped ? 0.0 : look > 0 ? std::min(x.free_progress, look) / look : 1.0;
    t.velocity = std::max(0.0, linear_speed_mm_s(x.speeds)) / vmax;
    lo = {std::min(lo.heading, t.heading), std::min(lo.clearance, t.clearance),
          std::min(lo.velocity, t.velocity)};
    hi = {std::max(hi.heading, t.heading), std::max(hi.clearance, t.clearance),
          std::max(hi.velocity, t.velocity)};
  }
  // Min-max normalisation over the admissible set: each term spans [0, 1] this cycle, so a
  // term whose values differ little between samples (heading from far away) still steers.
  const auto norm = [](double v, double a, double b) {
    return b - a > 1e-12 ? (v - a) / (b - a) : 0.0;
  };
  const DwaWeights& w = params_.weights;
  // Approaching the final target: no faster than what can still stop on it, unless the window
  // allows nothing slower (then the slowest braking samples stay in).
  const double distance = geometry::distance(input.pose.position(), input.target);
  const double slowest_mm_s = std::max(0.0, std::abs(linear_speed_mm_s(input.measured)) -
                                                limits_.wheels.max_accel_mm_s2 * limits_.cycle_s);
  const double cap_mm_s = input.stop_at_target
                              ? std::max(std::sqrt(2.0 * limits_.wheels.max_accel_mm_s2 * distance),
                                         slowest_mm_s + 1e-9)
                              : kInf;
  for (std::size_t i = 0; i < s.size(); ++i) {
    Sample& x = s[i];
    if (!x.admissible) {
      x.score = kInf;
      continue;
    }
    const double speed_mm_s = std::abs(linear_speed_mm_s(x.speeds));
    if (speed_mm_s > cap_mm_s) {
      x.score = 1e6 + speed_mm_s;  // only when nothing slower is admissible: the slowest
      continue;
    }
    const Terms& t = terms_[i];
    x.score = -(w.heading * norm(t.heading, lo.heading, hi.heading) +
                w.clearance * norm(t.clearance, lo.clearance, hi.clearance) +
                w.velocity * norm(t.velocity, lo.velocity, hi.velocity));
  }
}

void Controller::rank_gdwa(const CycleInput& input) {
  const geometry::Vec2 heading{std::cos(input.pose.theta_rad), std::sin(input.pose.theta_rad)};
  for (Sample& x : samples_.samples()) {
    if (!x.admissible) {
      x.score = kInf;
      continue;
    }
    const collision::Motion m = collision::motion_from_wheel_speeds(
        input.pose, x.speeds.left_mm_s, x.speeds.right_mm_s, limits_.wheel_base_mm);
    const double rate =
        collision::progress_per_s(x.speeds.left_mm_s, x.speeds.right_mm_s, limits_.wheel_base_mm);
    const double progress = rate * params_.horizon_s;
    const geometry::Pose p = params_.fast_paths ? collision::pose_after(m, progress, heading)
                                                : collision::pose_after(m, progress);
    const double nf = input.field->value_mm(p.position());
    x.score = std::isfinite(nf) ? nf : kInf;
    if (!std::isfinite(nf)) x.admissible = false;
  }
}

CycleResult Controller::turn_first(const CycleInput& input, const SamplingContext& context,
                                   double heading_error_rad, CycleResult result) {
  (void)input;
  samples_.clear();
  const double half_base = 0.5 * limits_.wheel_base_mm;
  const DynamicWindow& w = context.window;
  // Turn rates omega with (v_l, v_r) = (-omega W/2, omega W/2) inside the window.
  const double lo = std::max(-w.left_max_mm_s, w.right_min_mm_s) / half_base;
  const double hi = std::min(-w.left_min_mm_s, w.right_max_mm_s) / half_base;
  result.status = CycleStatus::turning_in_place;
  if (lo > hi) {
    // Too fast to turn on the spot this cycle: brake along the arc first.
    result.command =
        braking_command(input.measured, limits_.wheels.max_accel_mm_s2, limits_.cycle_s);
    return result;
  }
  // The fastest turn that can still stop at the desired heading: omega T + omega^2 / (2 alpha)
  // <= |error|, with alpha the angular deceleration when both wheels brake at the limit.
  const double alpha = limits_.wheels.max_accel_mm_s2 / half_base;
  const double t = limits_.cycle_s;
  const int tries = std::max(2, params_.sampler.resolution);
  SamplerConfig config = params_.sampler;
  config.lookahead_mm = 0.0;
  const double slowest = std::clamp(0.0, lo, hi);  // standing still when the window allows it
  // The short way round first; when a corner would touch that way, the long way.
  for (const double way : {1.0, -1.0}) {
    const double e = way > 0 ? std::abs(heading_error_rad)
                             : 2.0 * std::numbers::pi - std::abs(heading_error_rad);
    const double sign = (heading_error_rad >= 0 ? 1.0 : -1.0) * way;
    config.lookahead_rad = e;  // the check looks as far as the turn must go
    const double stoppable = alpha * (-t + std::sqrt(t * t + 2.0 * e / alpha));
    const double want = std::clamp(sign * stoppable, lo, hi);
    for (int k = 0; k < tries && !samples_.full(); ++k) {
      // From the wanted rate towards the slowest reachable one (not standing still: that
      // would not turn).
      const double omega = want + (slowest - want) * static_cast<double>(k) / tries;
      if (omega * sign <= 0.0) break;
      const Sample& s =
          samples_.push(check_sample(context, {-omega * half_base, omega * half_base}, config));
      ++result.stats.checks;
      ++result.stats.examined;
      // A turn that has to stop short of the heading (a corner, an opponent within the sweep)
      // is no turn first: taking its first sliver every cycle turns the robot back and forth
      // on the spot for ever. Then the whole window is ranked instead.
      const bool turns_through = s.free_progress >= e - 1e-9;
      if (s.admissible && turns_through) {
        ++result.stats.admissible;
        result.chosen = static_cast<int>(samples_.size() - 1);
        result.command = s.speeds;
        return result;
      }
    }
  }
  result.command = braking_command(input.measured, limits_.wheels.max_accel_mm_s2, limits_.cycle_s);
  return result;
}

}  // namespace nav::dwa
