# A Eurobot-style 3000 x 2000 mm table: a concave stage on the far edge, construction areas
# and ramps against the borders, pillars (circles), and two robot shapes, with an arm that opens.
format: tablenav-map/1
name: eurobot
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 260
  max_wheel_speed_mm_s: 800
  max_wheel_accel_mm_s2: 1500
  cycle_s: 0.02
  shapes:
    default: [[-100, -140], [140, -140], [140, 140], [-100, 140]]
    arm_open: [[-100, -140], [140, -140], [140, -40], [250, -40], [250, 40], [140, 40], [140, 140],
               [-100, 140]]
obstacles:
  # the stage: a T against the far edge (concave, two reflex vertices)
  - name: stage
    polygon: [[1050, 2000], [1050, 1850], [1350, 1850], [1350, 1550], [1650, 1550], [1650, 1850],
              [1950, 1850], [1950, 2000]]
  - {name: ramp_left, polygon: [[0, 1350], [150, 1350], [150, 1650], [0, 1650]]}
  - {name: ramp_right, polygon: [[2850, 1350], [3000, 1350], [3000, 1650], [2850, 1650]]}
  - {name: depot_left, polygon: [[600, 0], [900, 0], [900, 120], [600, 120]]}
  - {name: depot_right, polygon: [[2100, 0], [2400, 0], [2400, 120], [2100, 120]]}
  - {name: wall_middle, polygon: [[1450, 0], [1550, 0], [1550, 300], [1450, 300]]}
  - {name: crate_a, polygon: [[700, 700], [850, 640], [910, 790], [760, 850]]}
  - {name: crate_b, polygon: [[2090, 640], [2240, 700], [2180, 850], [2030, 790]]}
  - {name: dock_corner, polygon: [[0, 0], [300, 0], [0, 300]]}
  - {name: ledge, polygon: [[2500, 1000], [2800, 1000], [2800, 1080], [2500, 1080]]}
  - {name: pillar_a, circle: {center: [1100, 1100], radius_mm: 60}}
  - {name: pillar_b, circle: {center: [1900, 1100], radius_mm: 60}}
  - {name: totem, circle: {center: [1500, 900], radius_mm: 125}}
  - {name: buoy, circle: {center: [450, 1500], radius_mm: 40, sides: 12}}
goals:
  start: [400, 500, 0]
  target: [2600, 500, 180]
  stage_front: [1500, 1250, 90]
  far_left: [450, 1775, 0]
  far_right: [2550, 1750, 0]
# The two colours' halves mirror across x = 1500 (nav-run --side); these stand on one side only.
symmetry: {axis: x, at_mm: 1500, one_sided: [crate_a, crate_b, dock_corner, ledge, buoy]}
