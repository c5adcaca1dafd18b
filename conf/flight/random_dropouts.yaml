# Seeded link dropouts: one or two times in a flight a drone loses its link to the ground station
# for 3 to 6 s (drone, time in [0.1 T, 0.9 T] and duration drawn from the run's seed). Meanwhile
# its autopilot hovers at the reference position it had when the link went, and the replanner
# cannot reach it; when the link is back, the plan has moved on. The controller alone then chases
# the reference in a straight line; the replanner plans a reconnection that keeps out of the
# obstacles (and detours to a target missed meanwhile). A linked drone whose reference would come
# within delta_min of a silent drone's hover point in the next 3 s stops and holds clear of it, and
# goes on once its plan is clear (yield_to_silent). experiment=dropout_seeds flies each seed
# with the replanner on and off.
name: random_dropouts
enabled: true
rate_hz: 100.0
disturbances:
  random:
    dropouts: [1, 2]
    dropout_duration_s: [3.0, 6.0]
replanner:
  enabled: true
  T_e: 0.25
  T_g: 2.0
  eta: 0.5
  min_lead_s: 1.5
  lookahead: 3
  start: measured
  budget_ms: 500
  hold_force_N: 3.0
  accept: better
  accept_margin_m: 0.02
  recover: true
  yield_to_silent: true
  yield_horizon_s: 3.0
