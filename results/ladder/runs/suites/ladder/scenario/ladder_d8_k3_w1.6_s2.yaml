# ladder instance ladder_d8_k3_w1.6_s2: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d8_k3_w1.6_s2
description: 'generated power line: 3 tower(s), 8 drones, 16 targets, 0 extra obstacles, homes perimeter, seed 2, T = 1.6
  x T_est (24.0 s)'
params: {Ts: 0.05, T: 39.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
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
    lo: [21.577, 10.332, 14.598]
    hi: [23.577, 12.332, 16.598]
- name: tr8
  box:
    lo: [30.896, 6.984, 15.197]
    hi: [32.896, 8.984, 17.197]
- name: tr9
  box:
    lo: [22.115, 11.148, 9.247]
    hi: [24.115, 13.148, 11.247]
- name: tr10
  box:
    lo: [23.924, 12.549, 18.091]
    hi: [25.924, 14.549, 20.091]
- name: tr11
  box:
    lo: [29.908, 11.119, 8.255]
    hi: [31.908, 13.119, 10.255]
- name: tr12
  box:
    lo: [47.488, 12.773, 17.613]
    hi: [49.488, 14.773, 19.613]
- name: tr13
  box:
    lo: [43.866, 3.478, 17.191]
    hi: [45.866, 5.478, 19.191]
- name: tr14
  box:
    lo: [42.921, 4.06, 11.879]
    hi: [44.921, 6.06, 13.879]
- name: tr15
  box:
    lo: [41.027, 7.48, 14.121]
    hi: [43.027, 9.48, 16.121]
- name: tr16
  box:
    lo: [49.238, 4.19, 12.258]
    hi: [51.238, 6.19, 14.258]
homes:
- name: home1
  start: [9.75, 1.5, 1.0]
  box:
    lo: [9.0, 0.75, 0.0]
    hi: [10.5, 2.25, 2.0]
- name: home2
  start: [26.25, 1.5, 1.0]
  box:
    lo: [25.5, 0.75, 0.0]
    hi: [27.0, 2.25, 2.0]
- name: home3
  start: [42.75, 1.5, 1.0]
  box:
    lo: [42.0, 0.75, 0.0]
    hi: [43.5, 2.25, 2.0]
- name: home4
  start: [52.5, 8.25, 1.0]
  box:
    lo: [51.75, 7.5, 0.0]
    hi: [53.25, 9.0, 2.0]
- name: home5
  start: [44.25, 16.5, 1.0]
  box:
    lo: [43.5, 15.75, 0.0]
    hi: [45.0, 17.25, 2.0]
- name: home6
  start: [27.75, 16.5, 1.0]
  box:
    lo: [27.0, 15.75, 0.0]
    hi: [28.5, 17.25, 2.0]
- name: home7
  start: [11.25, 16.5, 1.0]
  box:
    lo: [10.5, 15.75, 0.0]
    hi: [12.0, 17.25, 2.0]
- name: home8
  start: [1.5, 9.75, 1.0]
  box:
    lo: [0.75, 9.0, 0.0]
    hi: [2.25, 10.5, 2.0]
allocation: balanced
window_grid_s: 0.5
suite:
  name: ladder
  instance: ladder_d8_k3_w1.6_s2
  seed: 2
  variation: {n_drones: 8, targets_per_drone: 2, towers: 3, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 8b25e3863e12826e12b7da6a40d04fdc5d61a6acd1bd052221be535e0ec81b99
