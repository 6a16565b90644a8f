# Two CiA 402 drives (CANopen profile velocity) for the robot in maps/eurobot.yaml; velocities in
# rpm, positions in encoder counts (4096 per revolution). Format: docs/can.md.
format: tablenav-drives/1
protocol: cia402
wheel:
  diameter_mm: 72
  gear_ratio: 1
left:  {node: 1, sign: -1}
right: {node: 2, sign: 1}
cia402:
  velocity_units_per_rev_s: 60    # 0x60FF / 0x606C in rpm
  position_units_per_rev: 4096    # 0x6064 in encoder counts
  pdo_period_s: 0.01
  heartbeat_period_s: 0.1
  sdo_timeout_s: 0.05
  sdo_retries: 3
safety:
  stale_periods: 3
  max_send_failures: 3
  startup_zero_cycles: 2
  shutdown_zero_cycles: 2
  enable_timeout_s: 2
