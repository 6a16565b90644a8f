# Two custom wheel controllers described signal by signal (protocol: mapped) for the robot in
# maps/eurobot.yaml: both setpoints in one frame (0.1 mm/s per unit), the left wheel's speed,
# travel and fault code in one frame, the right wheel's in float32 and a heartbeat of its own.
# Signals are at the wheel (mm/s, mm), so no wheel section is needed. Format: docs/can.md.
format: tablenav-drives/1
protocol: mapped
left:  {sign: -1}             # mirrored motor: the controller counts backwards for "forward"
right: {sign: 1}
mapped:
  left:
    setpoint: {id: 0x300, dlc: 4, offset_bits: 0, bits: 16, type: signed, scale: 0.1}
    velocity: {id: 0x310, offset_bits: 0, bits: 16, type: signed, scale: 0.1, period_s: 0.01}
    position: {id: 0x310, offset_bits: 16, bits: 32, type: signed, endian: big, scale: 0.01}
    fault:    {id: 0x310, offset_bits: 48, bits: 8, type: unsigned}
  right:
    setpoint:  {id: 0x300, dlc: 4, offset_bits: 16, bits: 16, type: signed, scale: 0.1}
    velocity:  {id: 0x311, offset_bits: 0, bits: 32, type: float32, period_s: 0.01}
    position:  {id: 0x311, offset_bits: 32, bits: 32, type: float32}
    heartbeat: {id: 0x18FF0001, period_s: 0.1}
safety:
  stale_periods: 3            # odometry older than 30 ms, the right heartbeat older than 300 ms
  max_send_failures: 3
  startup_zero_cycles: 2
  shutdown_zero_cycles: 2
  enable_timeout_s: 2
