# An opponent parked in the corridor below the U-trap, on the navigation function's way to a goal
# below the trap's mouth. The NF knows only the walls: GDWA/RHC must take the planned way over the
# trap instead of descending the NF into the opponent (it used to swing between the two until
# the time limit; found by the soak).
opponent:
  radius_mm: 150
  speed_mm_s: 0
  waypoints: [[1550, 250]]
