# The paper's Fig. 6 case: two major unexpected disturbances during the power-tower mission,
# each a 1 s push of 12 N (0.8 g on a 1.5 kg drone) across a drone's path, and the
# event-triggered replanner (Sec. IV-B) bringing the drone back to the next topic waypoint.
# flight.replanner.enabled=false flies the same pushes without it.
name: paper_disturbances
enabled: true
rate_hz: 100.0
disturbances:
  pushes:
    - {t: 12.0, duration: 1.0, force: [0.0, 12.0, 0.0], drone: 1}
    - {t: 30.0, duration: 1.0, force: [-12.0, 0.0, 0.0], drone: 2}
replanner:
  enabled: true
  T_e: 0.25        # event-check period (s), a multiple of Ts
  T_g: 2.0         # topic waypoint period (s)
  eta: 0.5         # trigger threshold (m)
  min_lead_s: 1.5  # rejoin no sooner than this after a trigger (s)
  lookahead: 3     # later topic waypoints tried when the next one cannot be reached
  start: measured  # a segment starts at the measured state (Sec. IV-B); "position": measured position,
                   # the reference's velocity and acceleration
  budget_ms: 500   # wall time a trigger may spend before the drone goes back to the plan
  hold_force_N: null  # (not the paper's) hold triggers while an estimated external force > this acts
  accept: always      # every checked segment is flown (Sec. IV-B); "better": only one predicted to beat the controller
