# A corridor 1300 mm wide and 1600 mm long between two long blocks, for head-on meetings.
format: tablenav-map/1
name: corridor
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 260
  max_wheel_speed_mm_s: 800
  max_wheel_accel_mm_s2: 1500
  cycle_s: 0.02
  shapes:
    default: [[-100, -140], [140, -140], [140, 140], [-100, 140]]
obstacles:
  - {name: block_low, polygon: [[700, 0], [2300, 0], [2300, 350], [700, 350]]}
  - {name: block_high, polygon: [[700, 1650], [2300, 1650], [2300, 2000], [700, 2000]]}
goals:
  start: [350, 1000, 0]
  target: [2650, 1000, 0]
