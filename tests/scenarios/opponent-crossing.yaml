# An opponent crossing the table bottom to top while we drive left to right, then parking away.
opponent:
  radius_mm: 150
  speed_mm_s: 200
  start_s: 0.5
  waypoints: [[2000, 200], [2000, 1650]]
