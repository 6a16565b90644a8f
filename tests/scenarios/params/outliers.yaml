# sensing.yaml with a lying localisation: 2 % outliers throughout and a 1 s burst where every
# sample is 300 mm off. The χ² gate must refuse them.
sim:
  latency_s: 0.04
  ticks_per_mm: 20
  slip_stddev: 0.005
  seed: 7
  localisation: {rate_hz: 10, sigma_mm: 5, sigma_deg: 0.5, latency_s: 0.05, outliers: 0.02, outlier_burst: [2.0, 1.0]}
  detector: {rate_hz: 10, sigma_mm: 15, latency_s: 0.08, miss_rate: 0.1}
controller:
  latency_s: 0.04
