# The end-to-end match's adversary (tests/unit/test_service_e2e.cpp, symmetric table): a robot
# that never gives way, back and forth at 400 mm/s all match long across the passage between
# block_a, pillar_a and the centre block that most of the match's routes take. Its lane keeps
# clear of the goals' outlines: a robot parked at a goal in the lane of a robot that never gives
# way is hit whatever it does (docs/service.md).
opponent:
  radius_mm: 150
  speed_mm_s: 400
  start_s: 0.0
  loop: true
  waypoints: [[720, 1035], [1180, 1035]]
