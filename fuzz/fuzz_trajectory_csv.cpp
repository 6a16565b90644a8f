// nav-run / nav-sim trajectory logs as nav-render reads them (--trajectory).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "nav/trajectory/log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nav::fuzz::expect_only_nav_errors([&] {
    const nav::trajectory::Trajectory t = nav::trajectory::parse_csv(text, "trajectory.csv");
    if (t.rows.empty()) std::abort();  // documented: no rows is an error
  });
  return 0;
}
