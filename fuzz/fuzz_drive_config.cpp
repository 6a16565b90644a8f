// tablenav-drives/1 YAML (nav-run/nav-sim --drives); an accepted configuration must also make
// working drives.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/wheel_drives.hpp"
#include "nav/drive/drive_session.hpp"
#include "nav/drive/supervisor.hpp"

namespace {
class NullBus final : public nav::can::Bus {
 public:
  nav::can::SendStatus try_send(const nav::can::CanFrame& f) noexcept override {
    return nav::can::is_valid(f) ? nav::can::SendStatus::ok
                                 : (std::abort(), nav::can::SendStatus::ok);
  }
  void poll(nav::can::Duration, nav::can::RxBatch& out) noexcept override { out.clear(); }
  int fd() const noexcept override { return -1; }
  const std::string& name() const noexcept override { return name_; }

 private:
  std::string name_ = "null0";
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nav::fuzz::expect_only_nav_errors([&] {
    const nav::can::DriveConfig config = nav::can::load_drive_config_string(text, "drives.yaml");
    NullBus bus;
    auto drives = nav::can::make_wheel_drives(bus, config);
    (void)nav::can::supervisor_limits(config);
    nav::can::MonoTime now{};
    for (int i = 0; i < 4; ++i) {
      (void)drives->send_velocity(100.0, -100.0);
      (void)drives->enable(now);
      drives->poll(nav::can::Duration{0});
      now += std::chrono::milliseconds(10);
    }
    (void)drives->idle();
  });
  return 0;
}
