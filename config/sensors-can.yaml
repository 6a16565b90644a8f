# Live sensors on nav-run's CAN bus (docs/sensing.md): a beacon system's pose frame and an
# opponent detector's frames, one per robot it tracks. Ids must not collide with the drives'.
format: tablenav-sensors/1
can:
  pose:
    id: 0x310
    dlc: 8
    x: {offset_bits: 0, bits: 16, type: signed, scale: 0.1}          # mm
    y: {offset_bits: 16, bits: 16, type: signed, scale: 0.1}         # mm
    theta: {offset_bits: 32, bits: 16, type: signed, scale: 0.0001}  # rad
    sigma_xy: {offset_bits: 48, bits: 8, type: unsigned, scale: 0.25}  # mm
    age: {offset_bits: 56, bits: 8, type: unsigned, scale: 0.001}    # s since the measurement
    sigma_theta_rad: 0.01
  robots:
    - id: 0x320
      x: {offset_bits: 0, bits: 16, type: signed}                    # mm
      y: {offset_bits: 16, bits: 16, type: signed}
      vx: {offset_bits: 32, bits: 12, type: signed, scale: 2}        # mm/s
      vy: {offset_bits: 44, bits: 12, type: signed, scale: 2}
      valid: {offset_bits: 56, bits: 1, type: unsigned}              # 0: not seen
      radius_mm: 180
      robot_id: 1
      latency_s: 0.08
    - id: 0x321
      x: {offset_bits: 0, bits: 16, type: signed}
      y: {offset_bits: 16, bits: 16, type: signed}
      vx: {offset_bits: 32, bits: 12, type: signed, scale: 2}
      vy: {offset_bits: 44, bits: 12, type: signed, scale: 2}
      valid: {offset_bits: 56, bits: 1, type: unsigned}
      radius_mm: 180
      robot_id: 2
      latency_s: 0.08
