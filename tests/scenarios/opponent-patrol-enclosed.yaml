# An opponent patrolling in front of a walled-in goal: the robot must report no path at once
# (the walls alone leave none), not wait for the opponent until the time limit.
opponent:
  radius_mm: 150
  speed_mm_s: 200
  loop: true
  waypoints: [[1000, 300], [1000, 1700]]
