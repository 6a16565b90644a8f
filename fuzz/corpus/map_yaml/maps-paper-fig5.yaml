# The simulated scene of Maróti et al. (SAMI 2013), Fig. 5: four rectangular obstacles between the
# start in one corner and the target in the opposite one.
format: tablenav-map/1
name: paper-fig5
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 280
  max_wheel_speed_mm_s: 400
  max_wheel_accel_mm_s2: 1000
  cycle_s: 0.05
  shapes:
    default: [[-100, -150], [150, -150], [150, 150], [-100, 150]]
obstacles:
  - {name: block_a, polygon: [[700, 300], [1000, 300], [1000, 900], [700, 900]]}
  - {name: block_b, polygon: [[1300, 1300], [1900, 1300], [1900, 1550], [1300, 1550]]}
  - {name: block_c, polygon: [[1500, 400], [1900, 400], [1900, 850], [1500, 850]]}
  - {name: block_d, polygon: [[2250, 900], [2500, 900], [2500, 1500], [2250, 1500]]}
goals:
  start: [250, 250, 0]
  target: [2700, 1700, 90]
  middle: [1150, 1100, 0]
