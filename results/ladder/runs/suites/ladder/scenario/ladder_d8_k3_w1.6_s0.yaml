# ladder instance ladder_d8_k3_w1.6_s0: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d8_k3_w1.6_s0
description: 'generated power line: 3 tower(s), 8 drones, 16 targets, 0 extra obstacles, homes perimeter, seed 0, T = 1.6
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
- name: tr5
  box:
    lo: [8.01, 3.422, 7.033]
    hi: [10.01, 5.422, 9.033]
- name: tr6
  box:
    lo: [9.263, 4.212, 13.498]
    hi: [11.263, 6.212, 15.498]
- name: tr7
  box:
    lo: [24.464, 12.758, 12.072]
    hi: [26.464, 14.758, 14.072]
- name: tr8
  box:
    lo: [30.921, 8.885, 8.491]
    hi: [32.921, 10.885, 10.491]
- name: tr9
  box:
    lo: [23.608, 3.609, 14.766]
    hi: [25.608, 5.609, 16.766]
- name: tr10
  box:
    lo: [29.304, 11.753, 15.658]
    hi: [31.304, 13.753, 17.658]
- name: tr11
  box:
    lo: [21.063, 7.207, 10.723]
    hi: [23.063, 9.207, 12.723]
- name: tr12
  box:
    lo: [50.577, 5.987, 11.294]
    hi: [52.577, 7.987, 13.294]
- name: tr13
  box:
    lo: [41.497, 5.828, 10.862]
    hi: [43.497, 7.828, 12.862]
- name: tr14
  box:
    lo: [42.115, 11.148, 17.683]
    hi: [44.115, 13.148, 19.683]
- name: tr15
  box:
    lo: [46.715, 12.949, 14.478]
    hi: [48.715, 14.949, 16.478]
- name: tr16
  box:
    lo: [50.319, 10.519, 16.992]
    hi: [52.319, 12.519, 18.992]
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
  instance: ladder_d8_k3_w1.6_s0
  seed: 0
  variation: {n_drones: 8, targets_per_drone: 2, towers: 3, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 1afb5ebb4e5e7824e87f006e52c1238f4adb0be8ea8d4a79092a7ad6925f9ba7
