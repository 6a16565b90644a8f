# A random table of the docking soak (tests/soak/nav-dock-soak --seed 1 --noisy, run 133): the
# goal (2841, 1032, -97) lies 8 mm from the table's right edge; planned with the docking margin
# alone its approach ran along the edge within 3 mm (tests/unit/test_run.cpp).
format: tablenav-map/1
name: edge-approach
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 260
  max_wheel_speed_mm_s: 800
  max_wheel_accel_mm_s2: 1500
  cycle_s: 0.02
  shapes:
    default: [[-100, -140], [140, -140], [140, 140], [-100, 140]]
obstacles:
  - {name: block0, polygon: [[2418, 1435], [2373, 1555], [2348, 1630], [2178, 1505], [2153, 1385], [2213, 1220], [2363, 1275], [2363, 1315], [2363, 1390]]}
  - {name: block1, polygon: [[2716, 560], [2881, 675], [2796, 660], [2691, 600], [2721, 740], [2391, 480], [2621, 205], [2636, 415], [2711, 485]]}
  - {name: block2, polygon: [[336, 140], [91, 225], [301, 40], [666, 30]]}
  - {name: disc3, circle: {center: [2469, 544], radius_mm: 64}}
