# An opponent that never gives way: back and forth across the robot's route at 400 mm/s, over
# and over. The robot must keep out of its predicted way (and may wait for it to pass).
opponent:
  radius_mm: 150
  speed_mm_s: 400
  start_s: 0.0
  loop: true
  waypoints: [[1800, 200], [1800, 1400]]
