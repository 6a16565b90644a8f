# An opponent parked 350 mm from the robot's fulcrum, right where the robot's corners would sweep
# if it turned on the spot towards the goal behind it. The turn cannot go through: the robot must
# back off or arc instead of taking a sliver of the turn every cycle (it used to rock on the spot
# until the time limit; found by the soak).
opponent:
  radius_mm: 150
  speed_mm_s: 0
  waypoints: [[600, 650]]
