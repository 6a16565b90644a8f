# A goal inside a closed ring of walls: there is no path.
format: tablenav-map/1
name: enclosed
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 280
  max_wheel_speed_mm_s: 400
  max_wheel_accel_mm_s2: 1000
  cycle_s: 0.05
  shapes:
    default: [[-100, -150], [150, -150], [150, 150], [-100, 150]]
obstacles:
  - {name: south, polygon: [[1800, 600], [2600, 600], [2600, 700], [1800, 700]]}
  - {name: north, polygon: [[1800, 1300], [2600, 1300], [2600, 1400], [1800, 1400]]}
  - {name: west, polygon: [[1800, 700], [1900, 700], [1900, 1300], [1800, 1300]]}
  - {name: east, polygon: [[2500, 700], [2600, 700], [2600, 1300], [2500, 1300]]}
goals:
  start: [500, 1000, 0]
  inside: [2200, 1000, 0]
