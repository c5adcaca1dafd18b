# ladder instance ladder_d2_k1_w1.25_s0: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d2_k1_w1.25_s0
description: 'generated power line: 1 tower(s), 2 drones, 4 targets, 0 extra obstacles, homes perimeter, seed 0, T = 1.25
  x T_est (24.0 s)'
params: {Ts: 0.05, T: 31.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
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
    lo: [2.74, 4.209, 10.237]
    hi: [4.74, 6.209, 12.237]
- name: tr2
  box:
    lo: [10.835, 9.273, 7.198]
    hi: [12.835, 11.273, 9.198]
- name: tr3
  box:
    lo: [7.936, 3.39, 17.953]
    hi: [9.936, 5.39, 19.953]
- name: tr4
  box:
    lo: [2.081, 4.895, 15.754]
    hi: [4.081, 6.895, 17.754]
homes:
- name: home1
  start: [12.0, 4.0, 1.0]
  box:
    lo: [11.25, 3.25, 0.0]
    hi: [12.75, 4.75, 2.0]
- name: home2
  start: [2.0, 14.0, 1.0]
  box:
    lo: [1.25, 13.25, 0.0]
    hi: [2.75, 14.75, 2.0]
allocation: balanced
window_grid_s: 0.5
suite:
  name: ladder
  instance: ladder_d2_k1_w1.25_s0
  seed: 0
  variation: {n_drones: 2, targets_per_drone: 2, towers: 1, obstacles: 0, tightness: 1.25, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 2275e6ea73e305c5af8cb8458bfb6bda656f42ae73225f51fbbe634ae8d185a4
