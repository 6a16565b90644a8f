# A harsher robot than noisy.yaml: 60 ms setpoint latency, coarse encoders (8 ticks/mm:
# 0.125 mm), 1 % wheel slip; localisation at 10 Hz (5 mm, 50 ms late) and the detector on.
sim:
  latency_s: 0.06
  ticks_per_mm: 8
  slip_stddev: 0.01
  seed: 11
  localisation: {rate_hz: 10, sigma_mm: 5, sigma_deg: 0.5, latency_s: 0.05}
  detector: {rate_hz: 10, sigma_mm: 15, latency_s: 0.08, miss_rate: 0.1}
controller:
  latency_s: 0.06
