// tablenav-sensors/1 YAML (nav-run --sensors); an accepted file must also make a working CAN
// codec (encode and decode of every configured frame) and valid filter parameters.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "nav/can/frame.hpp"
#include "nav/sensing/can_codec.hpp"
#include "nav/sensing/sensors_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nav::fuzz::expect_only_nav_errors([&] {
    const nav::sensing::SensorsConfig c =
        nav::sensing::load_sensors_config_string(text, "sensors.yaml");
    if (c.can_robot_count > nav::sensing::kMaxRobots) std::abort();
    if (c.tracker.drop_s <= c.tracker.stale_s) std::abort();
    nav::sensing::CanSensorCodec codec(c);
    nav::sensing::Message m;
    nav::can::CanFrame f;
    if (codec.encode_pose({1.0, 100.0, 200.0, true, 0.5, 5.0, 0.01}, 1.0, f)) {
      if (!nav::can::is_valid(f) || !codec.is_sensor_frame(f)) std::abort();
      (void)codec.decode(f, m);
    }
    for (std::size_t i = 0; i < c.can_robot_count; ++i) {
      if (!codec.encode_robot(i, {1, 100.0, 200.0, 150.0, true, 10.0, 20.0}, 1.0, 1.0, f)) {
        std::abort();
      }
      if (!nav::can::is_valid(f) || !codec.is_sensor_frame(f)) std::abort();
      (void)codec.decode(f, m);
    }
  });
  return 0;
}
