# Two opponents crossing the robot's way across the Eurobot table (with opponent-cross-b.yaml):
# this one goes bottom to top and back at 300 mm/s and gives way like a robot with avoidance.
opponent:
  radius_mm: 150
  speed_mm_s: 300
  start_s: 0.5
  loop: true
  give_way_mm: 400
  waypoints: [[1200, 1500], [1200, 300]]
