# A U-shaped trap opening towards the start: a purely local planner driven towards the goal
# enters the pocket and stalls there (the local minimum that global information removes).
format: tablenav-map/1
name: u-trap
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 280
  max_wheel_speed_mm_s: 400
  max_wheel_accel_mm_s2: 1000
  cycle_s: 0.05
  shapes:
    default: [[-100, -150], [150, -150], [150, 150], [-100, 150]]
obstacles:
  - name: trap
    polygon: [[1200, 500], [1900, 500], [1900, 1500], [1200, 1500], [1200, 1350], [1750, 1350],
              [1750, 650], [1200, 650]]
goals:
  start: [500, 1000, 0]
  target: [2600, 1000, 0]
  pocket: [1500, 1000, 0]
# The trap mirrors across y = 1000 (its mouth faces the start).
symmetry: {axis: y, at_mm: 1000}
