format: tablenav-map/1
name: bad
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 280
  max_wheel_speed_mm_s: 400
  max_wheel_accel_mm_s2: 1000
  cycle_s: 0.05
  shapes:
    default: [[-100, -150], [150, -150], [150, 150], [-100, 150]]
obstacles:
  - {name: rock_a, polygon: [[1000, 600], [1400, 600], [1400, 900], [1000, 900]]}
  - {name: rock_b, polygon: [[1600, 600], [2000, 600], [2000, 900], [1600, 900]]}
  - {name: totem, circle: {center: [1500, 1500], radius_mm: 125}}
goals:
  start: [250, 250, 0]
  target: [2700, 1700, 90]
symmetry: {axis: x, at_mm: 1500, one_sided: [rock_c]}
