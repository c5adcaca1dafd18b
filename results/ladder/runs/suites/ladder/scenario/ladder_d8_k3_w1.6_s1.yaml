# ladder instance ladder_d8_k3_w1.6_s1: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d8_k3_w1.6_s1
description: 'generated power line: 3 tower(s), 8 drones, 16 targets, 0 extra obstacles, homes perimeter, seed 1, T = 1.6
  x T_est (25.5 s)'
params: {Ts: 0.05, T: 41.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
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
    lo: [1.014, 7.629, 18.406]
    hi: [3.014, 9.629, 20.406]
- name: tr2
  box:
    lo: [9.085, 11.935, 18.384]
    hi: [11.085, 13.935, 20.384]
- name: tr3
  box:
    lo: [4.106, 12.627, 12.08]
    hi: [6.106, 14.627, 14.08]
- name: tr4
  box:
    lo: [8.345, 3.584, 11.91]
    hi: [10.345, 5.584, 13.91]
- name: tr5
  box:
    lo: [1.241, 6.467, 7.331]
    hi: [3.241, 8.467, 9.331]
- name: tr6
  box:
    lo: [3.599, 12.386, 16.461]
    hi: [5.599, 14.386, 18.461]
- name: tr7
  box:
    lo: [24.36, 12.723, 12.442]
    hi: [26.36, 14.723, 14.442]
- name: tr8
  box:
    lo: [29.329, 11.731, 11.837]
    hi: [31.329, 13.731, 13.837]
- name: tr9
  box:
    lo: [26.011, 3.0, 10.365]
    hi: [28.011, 5.0, 12.365]
- name: tr10
  box:
    lo: [30.856, 6.807, 15.697]
    hi: [32.856, 8.807, 17.697]
- name: tr11
  box:
    lo: [21.167, 6.719, 10.323]
    hi: [23.167, 8.719, 12.323]
- name: tr12
  box:
    lo: [48.662, 12.233, 18.639]
    hi: [50.662, 14.233, 20.639]
- name: tr13
  box:
    lo: [41.025, 7.496, 8.39]
    hi: [43.025, 9.496, 10.39]
- name: tr14
  box:
    lo: [42.431, 4.498, 16.32]
    hi: [44.431, 6.498, 18.32]
- name: tr15
  box:
    lo: [50.846, 9.231, 13.343]
    hi: [52.846, 11.231, 15.343]
- name: tr16
  box:
    lo: [48.676, 3.776, 13.114]
    hi: [50.676, 5.776, 15.114]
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
  instance: ladder_d8_k3_w1.6_s1
  seed: 1
  variation: {n_drones: 8, targets_per_drone: 2, towers: 3, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 1aaa5cfd00c2d96f0da264c0995e8a1ed9e2be2f8bb3d36ca6c8e7e762e02e9a
