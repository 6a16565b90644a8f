# The second crossing opponent (with opponent-cross-a.yaml): top to bottom and back at 350 mm/s,
# then it parks in the top right corner, out of the way; it gives way like a robot with its own
# avoidance. (It used to park at (2450, 250), 291 mm from the robot's goal: nearer than the two
# robots' radii, so no path could lead there.)
opponent:
  radius_mm: 150
  speed_mm_s: 350
  start_s: 1.0
  give_way_mm: 400
  waypoints: [[2050, 1450], [2050, 250], [2050, 1450], [2450, 1700]]
