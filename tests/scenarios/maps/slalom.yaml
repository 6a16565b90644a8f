# A slalom: three walls, each touching a table edge, leave 700 mm gaps at alternate ends.
format: tablenav-map/1
name: slalom
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 260
  max_wheel_speed_mm_s: 800
  max_wheel_accel_mm_s2: 1500
  cycle_s: 0.02
  shapes:
    default: [[-100, -140], [140, -140], [140, 140], [-100, 140]]
obstacles:
  - {name: wall_1, polygon: [[800, 0], [880, 0], [880, 1300], [800, 1300]]}
  - {name: wall_2, polygon: [[1500, 700], [1580, 700], [1580, 2000], [1500, 2000]]}
  - {name: wall_3, polygon: [[2200, 0], [2280, 0], [2280, 1300], [2200, 1300]]}
goals:
  start: [350, 350, 0]
  target: [2650, 1650, 0]
