#pragma once
// The run loop's side of the navigation service (nav-run --serve, docs/service.md): what crosses
// between the service thread (sockets, JSON, goal preparation: allocates, may block) and the
// control cycle (never allocates, never blocks). Three channels, all fixed size:
// - commands, service -> loop: a single-producer single-consumer ring of plain structs; a goal
//   travels as a pointer to a PreparedLeg the service made and keeps owning;
// - events, loop -> service: a second ring (started, reached, failed, ...);
// - the loop's status (pose, σ, state, remaining way): a snapshot the loop copies in under a
//   try-lock (skipped when the service holds it) and only while a client is connected, so a
//   loop without clients does no service work beyond two relaxed atomic loads.
// Who may free a PreparedLeg: the service, once ServiceLink::in_use says the loop is done with it.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>

#include "nav/geometry/vec2.hpp"

namespace nav::run {

struct PreparedLeg;
struct ShapeRuntime;

/// A fixed-capacity single-producer single-consumer queue (one thread pushes, one pops).
template <class T, std::size_t N>
class SpscRing {
  static_assert((N & (N - 1)) == 0, "capacity must be a power of two");

 public:
  bool push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == N) return false;
    slots_[head & (N - 1)] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  bool pop(T& value) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    value = slots_[tail & (N - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  bool empty() const noexcept {
    return tail_.load(std::memory_order_acquire) == head_.load(std::memory_order_acquire);
  }

 private:
  std::array<T, N> slots_{};
  std::atomic<std::size_t> head_{0}, tail_{0};
};

enum class ServiceCommandKind : std::uint8_t {
  go,             ///< follow `leg` (replacing the current goal, which fails as superseded)
  reshape,        ///< the current goal `goal_id` goes on with `leg` (another shape)
  set_shape,      ///< at rest: the shape the robot has now is `shape`
  cancel,         ///< the goal `goal_id` (< 0: whichever is current) fails as cancelled
  stop,           ///< the current goal fails as cancelled; the robot brakes and holds still
  set_pose,       ///< at rest: the pose estimate restarts at `pose` (and the simulated robot)
  start_match,    ///< the match clock starts
  estop,          ///< emergency stop: zero setpoints from this cycle on, for good
  strategy_lost,  ///< the strategy disconnected or fell silent (the loss policy applies)
};

struct ServiceCommand {
  ServiceCommandKind kind = ServiceCommandKind::stop;
  std::int64_t id = 0;       ///< the client's command id (the events about it carry it)
  std::int64_t goal_id = 0;  ///< go: the goal's id (= id); reshape / cancel: the goal concerned
  std::uint64_t seq = 0;     ///< go / reshape: the leg's sequence number (ServiceLink::in_use)
  PreparedLeg* leg = nullptr;
  ShapeRuntime* shape = nullptr;  ///< set_shape
  const char* shape_name = "";    ///< set_shape: a name that outlives the run (the ShapeSet's)
  geometry::Pose pose;            ///< set_pose
  bool stop_on_loss = true;       ///< strategy_lost: stop (true) or finish the current goal
};

/// Why a goal ended without being reached (the service's "failed" reasons, docs/service.md).
enum class FailReason : std::uint8_t {
  no_path,
  timed_out,
  blocked,
  drive_fault,
  cancelled,
  superseded,
  estop,
  match_over,
  strategy_lost,
  collision,  ///< simulation only: the true robot touched something
};
const char* to_string(FailReason reason);

enum class LoopEventKind : std::uint8_t {
  started,         ///< goal `id` is being followed (value: first path length, 0 before)
  reached,         ///< goal `id` reached (pose: where the estimate ended; value: its error, mm)
  failed,          ///< goal `id` ended: reason, message
  shape_set,       ///< command `id`: the shape switched (message: its name)
  rejected,        ///< command `id` refused by the loop (message: why)
  done,            ///< command `id` (stop, cancel, set_pose, start_match, estop) carried out
  match_started,   ///< the match clock started
  match_over,      ///< the match time is over: stopped for good
  drives_stopped,  ///< the supervisor stopped the drives (message: why); for good
  estop_input,     ///< the emergency-stop input (a CAN frame) was seen: stopped for good
};

struct LoopEvent {
  LoopEventKind kind = LoopEventKind::done;
  std::int64_t id = 0;
  FailReason reason = FailReason::cancelled;
  double t_s = 0.0;
  geometry::Pose pose;
  double value = 0.0;
  char message[200] = {};
};

enum class MatchState : std::uint8_t { none, waiting, running, over };
const char* to_string(MatchState state);

/// The loop's state for the service's progress events and status replies.
struct LoopStatus {
  double t_s = 0.0;
  geometry::Pose pose;  ///< the estimate (the world frame: the service mirrors it for side B)
  double sigma_mm = 0.0, sigma_theta_rad = 0.0;
  const char* localisation = "";  ///< estimate::to_string of the estimate's status
  const char* state = "idle";     ///< the cycle's status (leg follower or supervisor), or "idle"
  double speed_mm_s = 0.0;        ///< mean of the wheel speeds
  bool moving = false;            ///< a wheel turns faster than 5 mm/s
  std::int64_t goal_id = -1;      ///< the goal being followed, -1: none
  double goal_elapsed_s = 0.0;
  double remaining_mm = 0.0;  ///< along the path left (LegFollower::remaining_mm)
  double eta_s = 0.0;  ///< remaining_mm at the goal's mean speed so far (a floor of 200 mm/s)
  const char* shape = "default";
  MatchState match = MatchState::none;
  double match_elapsed_s = 0.0;
  bool estop = false;
  bool drives_stopped = false;
  int tracks = 0;
  std::uint64_t cycle = 0;
};

class ServiceLink {
 public:
  // --- the service thread ---
  /// false: the command queue is full (the caller rejects the command as busy).
  bool post(const ServiceCommand& command) noexcept { return commands_.push(command); }
  bool take_event(LoopEvent& event) noexcept { return events_.pop(event); }
  /// The latest status the loop published (blocks the loop's publish for the copy's time).
  LoopStatus status() const {
    std::lock_guard<std::mutex> lock(status_mutex_);
    return status_;
  }
  void set_client_connected(bool connected) noexcept {
    connected_.store(connected, std::memory_order_relaxed);
  }
  /// Whether the loop may still use the leg posted with sequence number `seq`: not yet taken,
  /// or taken and still being followed.
  bool in_use(std::uint64_t seq) const noexcept {
    if (seq > taken_.load(std::memory_order_acquire)) return true;
    return held_.load(std::memory_order_acquire) == seq;
  }
  /// Events the loop dropped because the ring was full.
  std::uint64_t dropped_events() const noexcept { return dropped_.load(); }

  // --- the control loop ---
  bool client_connected() const noexcept { return connected_.load(std::memory_order_relaxed); }
  bool has_command() const noexcept { return !commands_.empty(); }
  bool next_command(ServiceCommand& command) noexcept { return commands_.pop(command); }
  /// The loop now follows the leg of `seq` (0: none). Call after letting go of the previous.
  void hold(std::uint64_t seq) noexcept {
    held_.store(seq, std::memory_order_release);
    if (seq > taken_.load(std::memory_order_relaxed)) taken_.store(seq, std::memory_order_release);
  }
  /// Marks every leg up to `seq` as taken (a go the loop refused).
  void taken(std::uint64_t seq) noexcept {
    if (seq > taken_.load(std::memory_order_relaxed)) taken_.store(seq, std::memory_order_release);
  }
  void emit(const LoopEvent& event) noexcept {
    if (!events_.push(event)) dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  void publish(const LoopStatus& status) noexcept {
    if (!status_mutex_.try_lock()) return;  // the service is reading: next cycle
    status_ = status;
    status_mutex_.unlock();
  }

 private:
  SpscRing<ServiceCommand, 32> commands_;
  SpscRing<LoopEvent, 64> events_;
  mutable std::mutex status_mutex_;
  LoopStatus status_;
  std::atomic<bool> connected_{false};
  std::atomic<std::uint64_t> taken_{0}, held_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace nav::run
