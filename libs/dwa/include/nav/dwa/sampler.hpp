#pragma once
// Sampling the dynamic window (Maróti et al., Section IV.B): which wheel-speed pairs to examine
// and which of them are admissible. Four samplers behind one function:
//   grid               N x N lattice, one collision check per sample;
//   radial             rays from the origin of wheel-speed space through the window's far sides:
//                      every speed on a ray follows the same arc, so one check (at the ray's
//                      fastest point) gives the largest admissible speed, and every slower speed
//                      of the ray inside the window is admissible without a check of its own;
//   stochastic-grid    a seeded low-discrepancy (R2) sequence over the window, even coverage
//                      whenever the budget cuts it;
//   stochastic-radial  the rays in a seeded golden-ratio order along the far sides.
// Every sampler honours a budget (collision checks, deadline) and reports what it examined.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/moving_discs.hpp"
#include "nav/collision/world.hpp"
#include "nav/dwa/window.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::dwa {

enum class SamplerKind : std::uint8_t {
  grid = 0,               ///< N x N lattice, one check each
  radial = 1,             ///< rays through the far sides, one check per ray
  stochastic_grid = 2,    ///< seeded R2 sequence over the window, one check each
  stochastic_radial = 3,  ///< rays in a seeded golden-ratio order, one check per ray
};
const char* to_string(SamplerKind kind);  ///< "grid", "radial", "stochastic-grid", ...
std::optional<SamplerKind> parse_sampler_kind(std::string_view name);

struct SamplerConfig {
  SamplerKind kind = SamplerKind::radial;
  /// Window resolution: grid samples N x N; radial spaces rays and the samples on them by the
  /// same 1/(N-1) of the window's side, so both cover the window at equal density.
  int resolution = 21;
  std::uint64_t seed = 1;  ///< stochastic samplers; mixed with the cycle number
  /// Collision queries look this far ahead (mm, or rad when turning in place) beyond what
  /// admissibility needs, so a ranking can score clearance; 0 stops each query at the
  /// required progress (cheapest).
  double lookahead_mm = 0.0;
  double lookahead_rad = 1.5707963267948966;
  /// collision::QueryOptions::fast_filters of the checks and the moving discs' fast circle test;
  /// false: the plain reference arithmetic, the same samples, slower (reference timing and
  /// tests).
  bool fast_paths = true;
};

/// Limits of one sampling: whichever comes first ends it.
struct Budget {
  int max_checks = 1 << 30;  ///< collision checks
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

struct Sample {
  WheelSpeeds speeds;
  double required_progress = 0.0;  ///< what admissibility needs (mm, or rad turning in place)
  double free_progress = 0.0;      ///< what the check found, capped at its query's maximum
  double score = 0.0;              ///< filled by the ranking (lower is better); +inf if rejected
  std::int32_t ray = -1;           ///< radial samplers: the ray; -1 otherwise
  bool admissible = false;
  bool own_check = false;  ///< a collision check ran for this sample (radial: inferred if false)
  /// Free of the walls, refused for a tracked robot's predicted way only (moving discs): what an
  /// evasion may still take when nothing is admissible.
  bool disc_blocked = false;
};

/// What one sampling did.
struct SampleStats {
  int checks = 0;    ///< collision queries made
  int examined = 0;  ///< samples produced (checked or inferred)
  int admissible = 0;
  int rays = 0;                  ///< radial samplers: rays examined
  bool cut_by_budget = false;    ///< the budget ended it before the pattern was complete
  bool cut_by_capacity = false;  ///< the sample buffer was full
};

/// Preallocated sample storage: sampling never allocates.
class SampleSet {
 public:
  explicit SampleSet(std::size_t capacity = 0) { storage_.resize(capacity); }
  void reserve(std::size_t capacity) {
    if (storage_.size() < capacity) storage_.resize(capacity);
  }
  void clear() { size_ = 0; }
  bool full() const { return size_ == storage_.size(); }
  Sample& push(const Sample& s) { return storage_[size_++] = s; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return storage_.size(); }
  std::span<Sample> samples() { return {storage_.data(), size_}; }
  std::span<const Sample> samples() const { return {storage_.data(), size_}; }

 private:
  std::vector<Sample> storage_;
  std::size_t size_ = 0;
};

/// Everything a sampling needs about the robot this cycle.
struct SamplingContext {
  const collision::CollisionWorld* world = nullptr;
  geometry::Pose pose;
  DynamicWindow window;
  double wheel_base_mm = 0.0;
  double cycle_s = 0.0;
  double max_accel_mm_s2 = 0.0;
  std::span<const collision::MovingObstacle> moving{};
  /// Other robots moving at constant velocity (tracked opponents): each moving sample is also
  /// checked against them along its braking motion (docs/collision.md, "Moving discs").
  /// Ignored while disc_check is null.
  const collision::MovingDiscCheck* disc_check = nullptr;
  std::span<const collision::MovingDisc> discs{};
  /// After the braking motion stops, the robot stays checked where it stopped for this long
  /// (s): a sample that leaves it in a disc's predicted way is not admissible.
  double disc_dwell_s = 0.0;
  /// Exact moving-disc checks left this cycle (samples the conservative circle test cannot
  /// clear); counted down, null: none (such samples are not admissible).
  int* disc_exact_budget = nullptr;
  std::uint64_t cycle_index = 0;  ///< varies the stochastic sequences from cycle to cycle
  /// The real outline (no margin). When `world`'s outline overlaps an obstacle at the start (the
  /// robot is inside its margin), a motion's free progress also ends where the real outline
  /// would first come nearer an obstacle than it is now (sampled along the motion; null: no
  /// such limit). The overlap test alone lets through motions whose margin outline keeps its
  /// depth while the real outline closes in (docs/collision.md, "Overlap and recovery").
  const collision::CollisionWorld* exact_world = nullptr;
  /// The real outline's clearance at `pose`, up to kClosingInUpTo_mm (the
  /// controller computes it once per cycle when exact_world is set).
  double exact_clearance_mm = 0.0;
};

/// Clearances beyond this count as this for SamplingContext::exact_world.
inline constexpr double kClosingInUpTo_mm = 50.0;

/// Samples needed at most by a configuration (size SampleSet with it once, at set-up).
std::size_t sample_capacity(const SamplerConfig& config);

/// One admissibility check of a wheel-speed pair (what the grid does per sample).
Sample check_sample(const SamplingContext& context, WheelSpeeds speeds,
                    const SamplerConfig& config);

/// Fills `out` with the examined samples. No allocation, no exceptions.
SampleStats sample_window(const SamplingContext& context, const SamplerConfig& config,
                          const Budget& budget, SampleSet& out);

}  // namespace nav::dwa
