// nav-run's input files (libs/run/src/inputs.cpp): parameters, missions and opponents YAML, and
// the --goal argument. Input: 1 byte selecting which, then the text.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "nav/map/load.hpp"
#include "nav/run/mission.hpp"
#include "nav/run/params.hpp"

namespace {
const nav::map::Map& table() {
  static const nav::map::Map m = nav::map::load_map_file(FUZZ_SOURCE_DIR "/maps/eurobot.yaml");
  return m;
}

void check_leg(const nav::run::Leg& leg) {
  if (!std::isfinite(leg.goal.x_mm) || !std::isfinite(leg.goal.y_mm) ||
      !std::isfinite(leg.goal.theta_rad))
    std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t which = data[0] % 4;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  nav::fuzz::expect_only_nav_errors([&] {
    switch (which) {
      case 0: {
        const std::string path = nav::fuzz::input_file("params.yaml", data + 1, size - 1);
        (void)nav::run::load_params_file(path);
        break;
      }
      case 1: {
        const std::string path = nav::fuzz::input_file("mission.yaml", data + 1, size - 1);
        const nav::run::Mission m = nav::run::load_mission_file(path, table());
        for (const auto& leg : m.legs) check_leg(leg);
        break;
      }
      case 2: {
        const std::string path = nav::fuzz::input_file("opponent.yaml", data + 1, size - 1);
        const nav::run::OpponentScript o = nav::run::load_opponent_file(path);
        // Where it is must be defined at any time, before, during and after its route.
        for (const double t_s : {-1.0, 0.0, 0.5, 3.0, 100.0, 1e9}) {
          const nav::geometry::Vec2 p = o.position_at(t_s);
          if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
        }
        break;
      }
      default:
        check_leg(nav::run::parse_goal_argument(text, table()));
        break;
    }
  });
  return 0;
}
