# The second crossing opponent (with opponent-cross-a.yaml): top to bottom once at 350 mm/s,
# then it parks out of the way; it gives way like a robot with its own avoidance.
opponent:
  radius_mm: 150
  speed_mm_s: 350
  start_s: 1.0
  give_way_mm: 400
  waypoints: [[2050, 1450], [2050, 250], [2450, 250]]
