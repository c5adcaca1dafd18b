# ladder instance ladder_d1_k1_w1.6_s2: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d1_k1_w1.6_s2
description: 'generated power line: 1 tower(s), 1 drones, 2 targets, 0 extra obstacles, homes perimeter, seed 2, T = 1.6 x
  T_est (19.5 s)'
params: {Ts: 0.05, T: 32.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
workspace:
  box:
    lo: [0.0, 0.0, 0.0]
    hi: [14.0, 18.0, 23.0]
obstacles:
- name: tower
  prism:
    center: [7.0, 9.0]
    apothem: 3.0
    sides: 8
    z: [0.0, 20.0]
- name: camera
  box:
    lo: [6.0, 8.0, 20.0]
    hi: [8.0, 10.0, 21.5]
targets:
- name: tr1
  box:
    lo: [5.636, 12.987, 10.582]
    hi: [7.636, 14.987, 12.582]
- name: tr2
  box:
    lo: [7.963, 3.402, 8.103]
    hi: [9.963, 5.402, 10.103]
homes:
- name: home1
  start: [12.0, 16.0, 1.0]
  box:
    lo: [11.25, 15.25, 0.0]
    hi: [12.75, 16.75, 2.0]
allocation: balanced
window_grid_s: 0.5
suite:
  name: ladder
  instance: ladder_d1_k1_w1.6_s2
  seed: 2
  variation: {n_drones: 1, targets_per_drone: 2, towers: 1, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 55d74ddeaa5a8a646c2185ba638087fa5688561b69f5e3b2e3361d70e8986723
