# ladder instance ladder_d4_k3_w1.6_s2: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d4_k3_w1.6_s2
description: 'generated power line: 3 tower(s), 4 drones, 8 targets, 0 extra obstacles, homes perimeter, seed 2, T = 1.6 x
  T_est (22.5 s)'
params: {Ts: 0.05, T: 37.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
workspace:
  box:
    lo: [0.0, 0.0, 0.0]
    hi: [54.0, 18.0, 23.0]
obstacles:
- name: tower1
  prism:
    center: [7.0, 9.0]
    apothem: 3.0
    sides: 8
    z: [0.0, 20.0]
- name: camera1
  box:
    lo: [6.0, 8.0, 20.0]
    hi: [8.0, 10.0, 21.5]
- name: tower2
  prism:
    center: [27.0, 9.0]
    apothem: 3.0
    sides: 8
    z: [0.0, 20.0]
- name: camera2
  box:
    lo: [26.0, 8.0, 20.0]
    hi: [28.0, 10.0, 21.5]
- name: tower3
  prism:
    center: [47.0, 9.0]
    apothem: 3.0
    sides: 8
    z: [0.0, 20.0]
- name: camera3
  box:
    lo: [46.0, 8.0, 20.0]
    hi: [48.0, 10.0, 21.5]
- name: cable1_1
  box:
    lo: [8.0, 8.85, 19.717]
    hi: [14.0, 9.15, 21.35]
- name: cable1_2
  box:
    lo: [14.0, 8.85, 19.55]
    hi: [20.0, 9.15, 20.017]
- name: cable1_3
  box:
    lo: [20.0, 8.85, 19.717]
    hi: [26.0, 9.15, 21.35]
- name: cable2_1
  box:
    lo: [28.0, 8.85, 19.717]
    hi: [34.0, 9.15, 21.35]
- name: cable2_2
  box:
    lo: [34.0, 8.85, 19.55]
    hi: [40.0, 9.15, 20.017]
- name: cable2_3
  box:
    lo: [40.0, 8.85, 19.717]
    hi: [46.0, 9.15, 21.35]
targets:
- name: tr1
  box:
    lo: [5.636, 12.987, 10.582]
    hi: [7.636, 14.987, 12.582]
- name: tr2
  box:
    lo: [7.963, 3.402, 8.103]
    hi: [9.963, 5.402, 10.103]
- name: tr3
  box:
    lo: [1.957, 5.059, 15.743]
    hi: [3.957, 7.059, 17.743]
- name: tr4
  box:
    lo: [27.902, 12.624, 7.662]
    hi: [29.902, 14.624, 9.662]
- name: tr5
  box:
    lo: [25.219, 12.939, 14.889]
    hi: [27.219, 14.939, 16.889]
- name: tr6
  box:
    lo: [21.378, 6.093, 8.801]
    hi: [23.378, 8.093, 10.801]
- name: tr7
  box:
    lo: [41.441, 10.054, 15.032]
    hi: [43.441, 12.054, 17.032]
- name: tr8
  box:
    lo: [50.896, 6.984, 15.197]
    hi: [52.896, 8.984, 17.197]
homes:
- name: home1
  start: [18.0, 1.5, 1.0]
  box:
    lo: [17.25, 0.75, 0.0]
    hi: [18.75, 2.25, 2.0]
- name: home2
  start: [51.0, 1.5, 1.0]
  box:
    lo: [50.25, 0.75, 0.0]
    hi: [51.75, 2.25, 2.0]
- name: home3
  start: [36.0, 16.5, 1.0]
  box:
    lo: [35.25, 15.75, 0.0]
    hi: [36.75, 17.25, 2.0]
- name: home4
  start: [3.0, 16.5, 1.0]
  box:
    lo: [2.25, 15.75, 0.0]
    hi: [3.75, 17.25, 2.0]
allocation: balanced
window_grid_s: 0.5
suite:
  name: ladder
  instance: ladder_d4_k3_w1.6_s2
  seed: 2
  variation: {n_drones: 4, targets_per_drone: 2, towers: 3, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 3ef7c1b1f7a0be48cb1e0de00e0099a40f826694a7b5d8042ce679a07bf03c64
