# ladder instance ladder_d8_k1_w1.6_s2: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d8_k1_w1.6_s2
description: 'generated power line: 1 tower(s), 8 drones, 16 targets, 0 extra obstacles, homes perimeter, seed 2, T = 1.6
  x T_est (24.0 s)'
params: {Ts: 0.05, T: 39.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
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
- name: tr3
  box:
    lo: [1.957, 5.059, 15.743]
    hi: [3.957, 7.059, 17.743]
- name: tr4
  box:
    lo: [5.219, 12.939, 14.889]
    hi: [7.219, 14.939, 16.889]
- name: tr5
  box:
    lo: [1.378, 6.093, 8.801]
    hi: [3.378, 8.093, 10.801]
- name: tr6
  box:
    lo: [1.441, 10.054, 15.032]
    hi: [3.441, 12.054, 17.032]
- name: tr7
  box:
    lo: [10.896, 6.984, 15.197]
    hi: [12.896, 8.984, 17.197]
- name: tr8
  box:
    lo: [2.115, 11.148, 9.247]
    hi: [4.115, 13.148, 11.247]
- name: tr9
  box:
    lo: [9.908, 11.119, 8.255]
    hi: [11.908, 13.119, 10.255]
- name: tr10
  box:
    lo: [9.238, 4.19, 12.258]
    hi: [11.238, 6.19, 14.258]
- name: tr11
  box:
    lo: [4.233, 3.323, 11.068]
    hi: [6.233, 5.323, 13.068]
- name: tr12
  box:
    lo: [10.056, 10.924, 12.407]
    hi: [12.056, 12.924, 14.407]
- name: tr13
  box:
    lo: [10.878, 6.902, 9.72]
    hi: [12.878, 8.902, 11.72]
- name: tr14
  box:
    lo: [9.695, 11.368, 18.613]
    hi: [11.695, 13.368, 20.613]
- name: tr15
  box:
    lo: [5.589, 3.017, 17.586]
    hi: [7.589, 5.017, 19.586]
- name: tr16
  box:
    lo: [9.904, 4.877, 18.477]
    hi: [11.904, 6.877, 20.477]
homes:
- name: home1
  start: [5.0, 2.0, 1.0]
  box:
    lo: [4.25, 1.25, 0.0]
    hi: [5.75, 2.75, 2.0]
- name: home2
  start: [11.0, 2.0, 1.0]
  box:
    lo: [10.25, 1.25, 0.0]
    hi: [11.75, 2.75, 2.0]
- name: home3
  start: [12.0, 7.0, 1.0]
  box:
    lo: [11.25, 6.25, 0.0]
    hi: [12.75, 7.75, 2.0]
- name: home4
  start: [12.0, 13.0, 1.0]
  box:
    lo: [11.25, 12.25, 0.0]
    hi: [12.75, 13.75, 2.0]
- name: home5
  start: [9.0, 16.0, 1.0]
  box:
    lo: [8.25, 15.25, 0.0]
    hi: [9.75, 16.75, 2.0]
- name: home6
  start: [3.0, 16.0, 1.0]
  box:
    lo: [2.25, 15.25, 0.0]
    hi: [3.75, 16.75, 2.0]
- name: home7
  start: [2.0, 11.0, 1.0]
  box:
    lo: [1.25, 10.25, 0.0]
    hi: [2.75, 11.75, 2.0]
- name: home8
  start: [2.0, 5.0, 1.0]
  box:
    lo: [1.25, 4.25, 0.0]
    hi: [2.75, 5.75, 2.0]
allocation: balanced
window_grid_s: 0.5
suite:
  name: ladder
  instance: ladder_d8_k1_w1.6_s2
  seed: 2
  variation: {n_drones: 8, targets_per_drone: 2, towers: 1, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: de9df175368f118fb8e3a66a4fbe0aab272bbc845a96bcaa06e8fc5fc0b5b5f7
