# Two ODrive axes (CAN Simple) driving the wheels of the robot in maps/eurobot.yaml
# (wheel base 260 mm, up to 800 mm/s = 3.5 wheel rev/s). nav-run's default drive configuration
# for a CAN bus; nav-sim simulates the same drives. Format: docs/can.md.
format: tablenav-drives/1
protocol: odrive
wheel:
  diameter_mm: 72             # 226 mm per wheel revolution
  gear_ratio: 1               # direct drive
left:  {node: 0, sign: -1}    # mirrored motor: turns backwards for "forward"
right: {node: 1, sign: 1}
odrive:
  encoder_period_s: 0.01      # set encoder_msg_rate_ms = 10 on the drives
  heartbeat_period_s: 0.1     # heartbeat_msg_rate_ms = 100
  input_mode: passthrough
  enable_retry_s: 0.2
safety:
  stale_periods: 3            # odometry older than 30 ms, a heartbeat older than 300 ms: stop
  max_send_failures: 3
  startup_zero_cycles: 2
  shutdown_zero_cycles: 2
  enable_timeout_s: 2
