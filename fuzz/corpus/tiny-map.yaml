# The smallest useful map: the seed of the bundle, npy and command-line corpora.
format: tablenav-map/1
name: tiny
table: {width_mm: 1000, height_mm: 800}
robot:
  wheel_base_mm: 200
  max_wheel_speed_mm_s: 400
  max_wheel_accel_mm_s2: 1000
  cycle_s: 0.05
  shapes:
    default: [[-60, -60], [60, -60], [60, 60], [-60, 60]]
obstacles:
  - name: block
    polygon: [[400, 300], [600, 300], [500, 500]]
goals:
  start: [150, 150, 0]
  target: [850, 650, 90]
