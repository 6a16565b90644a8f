# Purely local DWA: no tangent-graph path, the robot aims straight at the goal.
path:
  global_planning: false
goal:
  time_limit_s: 25
