# One concave obstacle with two reflex vertices that no single diagonal resolves: its minimum
# convex decomposition has three pieces (the situation of the paper's Fig. 1).
format: tablenav-map/1
name: concave-fig1
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 280
  max_wheel_speed_mm_s: 400
  max_wheel_accel_mm_s2: 1000
  cycle_s: 0.05
  shapes:
    default: [[-100, -150], [150, -150], [150, 150], [-100, 150]]
obstacles:
  - name: crown
    polygon: [[1100, 700], [1900, 700], [1900, 1300], [1700, 1000], [1500, 1300], [1300, 1000], [1100, 1300]]
goals:
  start: [400, 1000, 0]
  target: [2600, 1000, 0]
  notch: [1500, 1700, -90]
# The crown and the start and target mirror across x = 1500.
symmetry: {axis: x, at_mm: 1500}
