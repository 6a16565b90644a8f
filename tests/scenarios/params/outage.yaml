# sensing.yaml with the localisation silent for 3 s mid-run: dead reckoning, σ and margin grow.
sim:
  latency_s: 0.04
  ticks_per_mm: 20
  slip_stddev: 0.005
  seed: 7
  localisation: {rate_hz: 10, sigma_mm: 5, sigma_deg: 0.5, latency_s: 0.05, outage: [1.5, 3.0]}
  detector: {rate_hz: 10, sigma_mm: 15, latency_s: 0.08, miss_rate: 0.1}
controller:
  latency_s: 0.04
