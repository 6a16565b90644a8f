# Docking (docs/docking.md): goals where only the exact outline at the goal's heading fits. A
# pocket the robot's width plus 20 mm wide (10 mm each side), a rack to back up to, and the
# table's edge to face.
format: tablenav-map/1
name: docking
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 260
  max_wheel_speed_mm_s: 800
  max_wheel_accel_mm_s2: 1500
  cycle_s: 0.02
  shapes:
    default: [[-100, -140], [140, -140], [140, 140], [-100, 140]]
obstacles:
  # The pocket opens to the south: inside 300 mm wide (x 1350-1650), 300 mm deep (y 1400-1700).
  - {name: pocket_left, polygon: [[1250, 1400], [1350, 1400], [1350, 1700], [1250, 1700]]}
  - {name: pocket_right, polygon: [[1650, 1400], [1750, 1400], [1750, 1700], [1650, 1700]]}
  - {name: pocket_back, polygon: [[1250, 1700], [1750, 1700], [1750, 1800], [1250, 1800]]}
  - {name: rack, polygon: [[2700, 300], [2760, 300], [2760, 700], [2700, 700]]}
  - {name: crate, polygon: [[900, 600], [1100, 600], [1100, 800], [900, 800]]}
goals:
  start: [500, 1000, 0]
  pocket: [1500, 1550, 90]   # nose in, its front 10 mm from the back, 10 mm each side
  rack: [2590, 500, 180]     # its back 10 mm from the rack: reversing up to it
  wall: [600, 155, -90]      # facing the table's edge, 15 mm from it
