# config/drives-odrive.yaml with real-time margins for two processes under qemu-user
# (tests/cross/udp_loop.sh): the emulator translates each new code path on first use, so the
# first controller cycles take tens of ms and a loaded build machine delays them more. Stale
# feedback after 20 periods (200 ms) instead of 3; nav-sim's command watchdog is 0.5 s
# (--watchdog-s). The real margins are tested natively (tests/unit/test_can_e2e.cpp).
format: tablenav-drives/1
protocol: odrive
wheel:
  diameter_mm: 72
  gear_ratio: 1
left:  {node: 0, sign: -1}
right: {node: 1, sign: 1}
odrive:
  encoder_period_s: 0.01
  heartbeat_period_s: 0.1
  input_mode: passthrough
  enable_retry_s: 0.2
safety:
  stale_periods: 20
  max_send_failures: 3
  startup_zero_cycles: 2
  shutdown_zero_cycles: 2
  enable_timeout_s: 5
