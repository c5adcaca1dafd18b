# Fly the plan in gusty air: a steady breeze and random 1-cosine gusts, drawn from the run's seed.
name: gusts
enabled: true
rate_hz: 100.0
disturbances:
  steady_wind: [1.0, 0.5, 0.0]
  random:
    gusts: 4
    gust_speed_mps: [4.0, 8.0]
    gust_duration_s: [1.0, 3.0]
replanner:
  enabled: true
  T_e: 0.25
  T_g: 2.0
  eta: 0.5
