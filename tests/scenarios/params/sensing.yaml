# noisy.yaml's robot with the match's sensors: absolute localisation fused with odometry, and
# the other robots seen only through a detector (docs/sensing.md).
sim:
  latency_s: 0.04
  ticks_per_mm: 20
  slip_stddev: 0.005
  seed: 7
  localisation: {rate_hz: 10, sigma_mm: 5, sigma_deg: 0.5, latency_s: 0.05, dropout: 0.0, outliers: 0.0}
  detector: {rate_hz: 10, sigma_mm: 15, latency_s: 0.08, miss_rate: 0.1}
controller:
  latency_s: 0.04
