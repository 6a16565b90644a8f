# Live sensors over the local UDP endpoint (docs/sensing.md): a localisation process and an
# opponent detector on the robot computer send one JSON object per datagram to 127.0.0.1:5800.
format: tablenav-sensors/1
udp: {port: 5800, max_datagrams_per_cycle: 16}
pose_filter:
  wheel_variance_mm2_per_mm: 0.01   # each wheel's travel: σ² = 0.01 mm²/mm × |travel|
  turn_variance_rad2_per_rad: 0.0001
  initial_sigma_xy_mm: 10
  initial_sigma_theta_deg: 1
  max_delay_s: 0.2                  # older measurements are rejected
  gate_probability: 0.99            # χ² gate: 9.21 (x, y), 11.34 (x, y, θ)
  localised_timeout_s: 0.5
tracker:
  sigma_position_mm: 15
  sigma_acceleration_mm_s2: 300
  gate_mm: 400
  max_speed_mm_s: 1500
  stale_s: 0.5
  drop_s: 2.0
  sigma_k: 2
