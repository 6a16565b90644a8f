#pragma once
// The other robots on the table (opponents, our partner) from a detector's reports: up to
// kMaxTracks tracks, each a constant-velocity Kalman filter on (x, y, vx, vy). See
// docs/sensing.md.
//
// - update(t, detections): one detector report. Detections with an id go to the track of that
//   id; those without are associated by nearest neighbour (the closest detection-track pair
//   first) within a gate; the rest start tracks. The velocity is estimated from the positions
//   when the detector does not give it; a detection far outside the prediction's σ (a robot
//   turning round) raises the velocity's σ first (manoeuvre detection).
// - predict(t): every track predicted to the cycle's time. Stale policy (safe by design): a
//   track without updates for more than stale_s stops being extrapolated (its velocity is
//   unknown): its centre stays where the prediction put it at stale_s, its velocity reads 0,
//   and its radius grows at max_speed_mm_s for as long as it stays unseen; after drop_s it is
//   dropped.
// - Fixed-size storage, no allocation, no exceptions.
//
// Times are doubles in seconds on the monotonic clock, as for PoseFilter.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace nav::estimate {

inline constexpr std::size_t kMaxTracks = 4;

struct Detection {
  int id = -1;  ///< the detector's id of this robot, -1 when it gives none
  double x_mm = 0.0;
  double y_mm = 0.0;
  double radius_mm = 0.0;  ///< the robot's radius as detected (> 0)
  bool has_velocity = false;
  double vx_mm_s = 0.0;
  double vy_mm_s = 0.0;
};

struct TrackerParams {
  double sigma_position_mm = 15.0;     ///< σ of a detection's x and y
  double sigma_velocity_mm_s = 100.0;  ///< σ of a detection's vx and vy (when given)
  /// σ of the white-noise acceleration of the constant-velocity model (mm/s²): how hard the
  /// robots can change their velocity. At 1,500 the velocity of a robot seen at 10 Hz with
  /// σ 15 mm erred by up to 200 mm/s (nearly its speed); 300 still follows a turn within a
  /// few reports (docs/sensing.md).
  double sigma_acceleration_mm_s2 = 300.0;
  double initial_sigma_velocity_mm_s = 800.0;  ///< a new track's velocity σ (when not given)
  /// Nearest-neighbour gate: a detection farther than gate_mm + sigma_k × the track's position
  /// σ from every unassigned track's prediction starts a new track.
  double gate_mm = 400.0;
  double max_speed_mm_s = 1500.0;  ///< the robots' top speed: bounds velocities, grows stale radii
  double stale_s = 0.5;            ///< unseen this long: stale (no extrapolation, radius grows)
  double drop_s = 2.0;             ///< unseen this long: dropped
  double sigma_k = 2.0;            ///< the output radius adds sigma_k × the position σ
  /// Manoeuvre detection: a position innovation whose squared Mahalanobis distance exceeds
  /// manoeuvre_chi2 (13.82 is χ²(2) at 99.9 %) means the robot changed its velocity beyond the
  /// model; its velocity σ is then raised by manoeuvre_sigma_velocity_mm_s before the
  /// correction, so the estimate follows within a report or two instead of several. Off (0) by
  /// default: in the soak it reached fewer goals (the grown radius after a detected manoeuvre
  /// closed passages for a while) and touched as often (docs/sensing.md).
  double manoeuvre_chi2 = 0.0;
  double manoeuvre_sigma_velocity_mm_s = 250.0;
};

struct TrackOutput {
  int track_id = 0;  ///< ours: 1, 2, ... in order of creation, never reused
  int detector_id = -1;
  double x_mm = 0.0;  ///< predicted to the time predict() was given
  double y_mm = 0.0;
  double vx_mm_s = 0.0;  ///< 0 once stale
  double vy_mm_s = 0.0;
  double radius_mm = 0.0;        ///< as detected (the latest detection)
  double grown_radius_mm = 0.0;  ///< radius + sigma_k σ, + max speed × time stale
  double sigma_position_mm = 0.0;
  double sigma_velocity_mm_s = 0.0;
  double age_s = 0.0;      ///< since the last update
  double tracked_s = 0.0;  ///< since the track started
  std::uint32_t updates = 0;
  bool stale = false;
};

struct TrackerCounters {
  std::uint64_t detections = 0;
  std::uint64_t associated = 0;    ///< updated an existing track
  std::uint64_t started = 0;       ///< started a track
  std::uint64_t dropped = 0;       ///< tracks dropped after drop_s
  std::uint64_t ignored_full = 0;  ///< no free track and none stale to replace
  std::uint64_t ignored_late = 0;  ///< older than their track's last update
  std::uint64_t invalid = 0;       ///< non-finite values, radius <= 0, or a batch beyond capacity
  std::uint64_t manoeuvres = 0;    ///< corrections that raised the velocity σ (above)
};

class Tracker {
 public:
  /// Detections used from one report; more are counted invalid.
  static constexpr std::size_t kMaxDetections = 8;

  explicit Tracker(const TrackerParams& params) noexcept : params_(params) {}

  void update(double t_s, std::span<const Detection> detections) noexcept;
  /// The live tracks predicted to t_s (dropping those unseen for drop_s); valid until the next
  /// call.
  std::span<const TrackOutput> predict(double t_s) noexcept;
  void clear() noexcept;

  const TrackerCounters& counters() const noexcept { return counters_; }
  const TrackerParams& params() const noexcept { return params_; }
  std::size_t size() const noexcept;

 private:
  struct Track {
    bool live = false;
    int track_id = 0;
    int detector_id = -1;
    Eigen::Vector4d x = Eigen::Vector4d::Zero();  ///< at t_s
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    double t_s = 0.0;      ///< of the last update
    double first_s = 0.0;  ///< of the first detection
    double radius_mm = 0.0;
    std::uint32_t updates = 0;
  };
  void propagate(const Track& track, double dt, Eigen::Vector4d& x,
                 Eigen::Matrix4d& p) const noexcept;
  void correct(Track& track, double t_s, const Detection& d) noexcept;
  void start(double t_s, const Detection& d) noexcept;
  double gate_distance2(const Track& track, double t_s, const Detection& d) const noexcept;

  TrackerParams params_;
  std::array<Track, kMaxTracks> tracks_{};
  std::array<TrackOutput, kMaxTracks> out_{};
  int next_id_ = 1;
  TrackerCounters counters_;
};

}  // namespace nav::estimate
