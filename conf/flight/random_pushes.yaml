# Seeded disturbances like the paper's (Fig. 6): one or two pushes of 12 N for 1 s, horizontal,
# in a random direction, on a random drone at a random time in [0.1 T, 0.9 T], all drawn from
# the run's seed (so each seed is another disturbance case, and a seed flies the same pushes with
# the replanner on and off). experiment=disturbance_seeds flies both.
name: random_pushes
enabled: true
rate_hz: 100.0
disturbances:
  random:
    pushes: [1, 2]
    push_force_N: [12.0, 12.0]
    push_duration_s: [1.0, 1.0]
replanner:
  enabled: true
  T_e: 0.25
  T_g: 2.0
  eta: 0.5
  min_lead_s: 1.5
  lookahead: 3
  start: measured
  budget_ms: 500
  hold_force_N: 3.0   # triggers wait while a push still acts (the controller fights it)
  accept: better      # a checked segment is flown only when predicted to beat the controller's return
  accept_margin_m: 0.02
  recover: true       # detour to a target the controller's return is predicted to miss
