# The robot is told it starts 5 mm inside wall_middle; it really stands 5 mm clear of it.
sim:
  latency_s: 0.02
  ticks_per_mm: 20
  slip_stddev: 0.01
  start_error: [-10, 0, 0]
controller:
  latency_s: 0.02
