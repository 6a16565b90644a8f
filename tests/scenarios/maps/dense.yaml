# A dense table: staggered rows of crates and pillars, 480-580 mm between them (the robot's
# circumcircle is 396 mm across).
format: tablenav-map/1
name: dense
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 260
  max_wheel_speed_mm_s: 800
  max_wheel_accel_mm_s2: 1500
  cycle_s: 0.02
  shapes:
    default: [[-100, -140], [140, -140], [140, 140], [-100, 140]]
obstacles:
  - {name: c11, polygon: [[740, 290], [860, 290], [860, 410], [740, 410]]}
  - {name: c12, polygon: [[740, 940], [860, 940], [860, 1060], [740, 1060]]}
  - {name: c13, polygon: [[740, 1590], [860, 1590], [860, 1710], [740, 1710]]}
  - {name: p21, circle: {center: [1450, 650], radius_mm: 60}}
  - {name: p22, circle: {center: [1450, 1350], radius_mm: 60}}
  - {name: c31, polygon: [[2040, 290], [2160, 290], [2160, 410], [2040, 410]]}
  - {name: c32, polygon: [[2040, 940], [2160, 940], [2160, 1060], [2040, 1060]]}
  - {name: c33, polygon: [[2040, 1590], [2160, 1590], [2160, 1710], [2040, 1710]]}
  - {name: p41, circle: {center: [2550, 650], radius_mm: 50}}
  - {name: p42, circle: {center: [2550, 1350], radius_mm: 50}}
  - {name: p01, circle: {center: [1150, 1000], radius_mm: 50}}
  - {name: p02, circle: {center: [1750, 1000], radius_mm: 50}}
goals:
  start: [300, 1000, 0]
  target: [2750, 1000, 0]
