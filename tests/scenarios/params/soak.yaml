# The soak's robot (docs/testing.md): noisy.yaml with the 40 mm safety margin the soak drives with.
sim:
  latency_s: 0.04        # setpoints act two 20 ms cycles late
  ticks_per_mm: 20       # 0.05 mm encoder resolution
  slip_stddev: 0.005     # 0.5 % ground-speed error per wheel, redrawn every 0.1 s
  seed: 7
controller:
  latency_s: 0.04        # the controller knows its drives' latency and plans past it
path:
  safety_margin_mm: 40
