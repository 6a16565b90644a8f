#pragma once
// Drive configurations shared by the CAN tests.

namespace nav::test {

/// Two CiA 402 drives on nodes 3 and 4 (the left one mirrored) behind a 10:1 gear, PDOs every
/// 10 ms, heartbeats every 50 ms, a short SDO timeout for simulated time.
inline constexpr const char* kCia402DrivesYaml = R"(format: tablenav-drives/1
protocol: cia402
wheel: {diameter_mm: 100, gear_ratio: 10}
left: {node: 3, sign: -1}
right: {node: 4}
cia402: {velocity_units_per_rev_s: 60, position_units_per_rev: 4096, pdo_period_s: 0.01,
         heartbeat_period_s: 0.05, sdo_timeout_s: 0.05}
)";

}  // namespace nav::test
