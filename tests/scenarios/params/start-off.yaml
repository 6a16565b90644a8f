# sensing.yaml's robot placed by hand 60 mm and 3° off the start it is told (the pose filter
# starts with σ 5 mm, 1°: every measurement is outside the χ² gate at first). The filter must
# relocalise on the measurements that agree with each other (docs/sensing.md, Relocalisation).
sim:
  latency_s: 0.04
  ticks_per_mm: 20
  slip_stddev: 0.005
  seed: 7
  start_error: [50, -35, 3]
  localisation: {rate_hz: 10, sigma_mm: 5, sigma_deg: 0.5, latency_s: 0.05, dropout: 0.0, outliers: 0.0}
  detector: {rate_hz: 10, sigma_mm: 15, latency_s: 0.08, miss_rate: 0.1}
controller:
  latency_s: 0.04
