scenario:
  _target_: towerbench.scenarios.build_scenario
  name: power_tower_2d4t
  description: 2 drones, 4 targets around a 20 m observation tower (paper Fig. 3)
  params:
    Ts: 0.05
    T: 60.0
    v_max: 3.0
    a_max: 3.0
    delta_min: 3.0
    c: 5.0
    dwell_s: 1.0
  workspace:
    box:
      lo:
      - 0.0
      - 0.0
      - 0.0
      hi:
      - 14.0
      - 18.0
      - 23.0
  obstacles:
  - name: tower
    prism:
      center:
      - 7.0
      - 9.0
      apothem: 3.0
      sides: 8
      z:
      - 0.0
      - 20.0
  - name: camera
    box:
      lo:
      - 6.0
      - 8.0
      - 20.0
      hi:
      - 8.0
      - 10.0
      - 21.5
  - name: light_w
    box:
      lo:
      - 4.5
      - 8.5
      - 20.0
      hi:
      - 5.5
      - 9.5
      - 20.8
  - name: light_e
    box:
      lo:
      - 8.5
      - 8.5
      - 20.0
      hi:
      - 9.5
      - 9.5
      - 20.8
  - name: mast
    box:
      lo:
      - 3.0
      - 3.5
      - 0.0
      hi:
      - 4.0
      - 4.5
      - 12.0
  - name: shed
    box:
      lo:
      - 9.5
      - 12.5
      - 0.0
      hi:
      - 12.5
      - 14.0
      - 4.0
  targets:
  - name: tr1
    drone: 1
    window_s:
    - 0.0
    - 20.0
    box:
      lo:
      - 6.0
      - 3.0
      - 19.5
      hi:
      - 8.0
      - 5.0
      - 21.5
  - name: tr3
    drone: 1
    window_s:
    - 20.0
    - 40.0
    box:
      lo:
      - 1.5
      - 8.0
      - 16.0
      hi:
      - 3.5
      - 10.0
      - 18.0
  - name: tr2
    drone: 2
    window_s:
    - 0.0
    - 20.0
    box:
      lo:
      - 6.0
      - 13.0
      - 19.5
      hi:
      - 8.0
      - 15.0
      - 21.5
  - name: tr4
    drone: 2
    window_s:
    - 20.0
    - 40.0
    box:
      lo:
      - 10.5
      - 8.0
      - 16.0
      hi:
      - 12.5
      - 10.0
      - 18.0
  homes:
  - name: home1
    drone: 1
    start:
    - 2.0
    - 2.0
    - 1.0
    window_s:
    - 40.0
    - 60.0
    box:
      lo:
      - 1.0
      - 1.0
      - 0.0
      hi:
      - 3.0
      - 3.0
      - 2.0
  - name: home2
    drone: 2
    start:
    - 12.0
    - 16.0
    - 1.0
    window_s:
    - 40.0
    - 60.0
    box:
      lo:
      - 11.0
      - 15.0
      - 0.0
      hi:
      - 13.0
      - 17.0
      - 2.0
  mission:
    safe_d1: G[0,60](safe(d1))
    reach_tr1: F[0,19](G[0,1](in(tr1)))
    reach_tr3: F[20,39](G[0,1](in(tr3)))
    home_d1: F[40,60](in(home1))
    safe_d2: G[0,60](safe(d2))
    reach_tr2: F[0,19](G[0,1](in(tr2)))
    reach_tr4: F[20,39](G[0,1](in(tr4)))
    home_d2: F[40,60](in(home2))
    sep_d1_d2: G[0,60](dist(d1, d2) >= 3)
method:
  _target_: towerbench.methods.stl_planner.STLPlanner
  name: stl
  knot_dt: 1.0
  eval_dt: 0.5
  c: null
  min_encoding: epigraph
  fan_in: 16
  hull_splits: 2
  energy_weight: 0.0
  reg_weight: 0.0001
  rest_at_end: true
  cruise_mps: 1.5
  guess_margin_m: 1.0
  max_iter: 1000
  max_wall_time_s: 300.0
  tol: 0.0001
  print_level: 0
  linear_solver: mumps
  mumps_pivot_order: 6
  fallback: true
  lazy: true
  lazy_margin_m: 1.0
  hull_frac: 0.5
  lazy_min_leaves: 64
  lazy_rounds: 5
  polish: true
  trust_m: 0.5
  exact_margin_m: 0.4
  mu_strategy: adaptive
  warm_duals: true
  warm_mu_init: 0.0001
  exact_tol: 1.0e-06
flight:
  name: gusts
  enabled: true
  rate_hz: 100.0
  disturbances:
    steady_wind:
    - 1.0
    - 0.5
    - 0.0
    random:
      gusts: 4
      gust_speed_mps:
      - 4.0
      - 8.0
      gust_duration_s:
      - 1.0
      - 3.0
  replanner:
    enabled: true
    T_e: 0.25
    T_g: 2.0
    eta: 0.5
seed: 1
runs_dir: /tmp/regen_runs
force: false
harness:
  isolate: true
  timeout_s: 3600.0
