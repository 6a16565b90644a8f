# A table whose two halves mirror across x = 1500 with no one-sided obstacle (the team-side
# mirror test of nav-run --side): obstacles on the axis, mirrored pairs of polygons (one pair
# listed from another start vertex and the other way round), mirrored circles, and goals on both
# halves; two vaults (walled-off corners the robot fits in but cannot reach). The robot is
# eurobot's, with its two shapes.
format: tablenav-map/1
name: symmetric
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
  # on the axis: a T against the far edge and a block in the middle (each its own mirror image)
  - name: stage
    polygon: [[1200, 2000], [1200, 1880], [1420, 1880], [1420, 1700], [1580, 1700], [1580, 1880],
              [1800, 1880], [1800, 2000]]
  - {name: centre_block, polygon: [[1400, 800], [1600, 800], [1600, 1200], [1400, 1200]]}
  - {name: depot_a, polygon: [[600, 0], [900, 0], [900, 120], [600, 120]]}
  - {name: depot_b, polygon: [[2100, 0], [2400, 0], [2400, 120], [2100, 120]]}
  - {name: block_a, polygon: [[600, 500], [850, 500], [850, 700], [600, 700]]}
  - {name: block_b, polygon: [[2150, 700], [2150, 500], [2400, 500], [2400, 700]]}
  - {name: crate_a, polygon: [[700, 1300], [850, 1240], [910, 1390], [760, 1450]]}
  - {name: crate_b, polygon: [[2090, 1390], [2240, 1450], [2300, 1300], [2150, 1240]]}
  - {name: pillar_a, circle: {center: [1000, 1250], radius_mm: 60}}
  - {name: pillar_b, circle: {center: [2000, 1250], radius_mm: 60}}
  # vaults: the corners walled off, room for the robot inside and no way in (a goal with no path)
  - {name: vault_a_side, polygon: [[450, 0], [480, 0], [480, 480], [450, 480]]}
  - {name: vault_a_top, polygon: [[0, 450], [450, 450], [450, 480], [0, 480]]}
  - {name: vault_b_side, polygon: [[2520, 0], [2550, 0], [2550, 480], [2520, 480]]}
  - {name: vault_b_top, polygon: [[2550, 450], [3000, 450], [3000, 480], [2550, 480]]}
goals:
  start_a: [400, 1000, 0]
  start_b: [2600, 1000, 180]
  corner_a: [400, 1650, 90]
  corner_b: [2600, 1650, 90]
  block_a_face: [1005, 600, 180]
  block_b_face: [1995, 600, 0]
  centre_front: [1500, 500, -90]
  vault_a: [225, 225, 0]
  vault_b: [2775, 225, 180]
symmetry: {axis: x, at_mm: 1500}
