# ladder instance ladder_d8_k1_w2.5_s0: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d8_k1_w2.5_s0
description: 'generated power line: 1 tower(s), 8 drones, 16 targets, 0 extra obstacles, homes perimeter, seed 0, T = 2.5
  x T_est (24.0 s)'
params: {Ts: 0.05, T: 61.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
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
    lo: [4.464, 12.758, 12.072]
    hi: [6.464, 14.758, 14.072]
- name: tr8
  box:
    lo: [10.999, 7.912, 18.77]
    hi: [12.999, 9.912, 20.77]
- name: tr9
  box:
    lo: [9.304, 11.753, 15.658]
    hi: [11.304, 13.753, 17.658]
- name: tr10
  box:
    lo: [1.02, 8.444, 17.674]
    hi: [3.02, 10.444, 19.674]
- name: tr11
  box:
    lo: [6.607, 12.963, 7.624]
    hi: [8.607, 14.963, 9.624]
- name: tr12
  box:
    lo: [1.873, 10.822, 9.382]
    hi: [3.873, 12.822, 11.382]
- name: tr13
  box:
    lo: [1.0, 8.003, 12.103]
    hi: [3.0, 10.003, 14.103]
- name: tr14
  box:
    lo: [9.545, 11.526, 10.46]
    hi: [11.545, 13.526, 12.46]
- name: tr15
  box:
    lo: [5.378, 12.961, 17.357]
    hi: [7.378, 14.961, 19.357]
- name: tr16
  box:
    lo: [10.668, 6.209, 10.142]
    hi: [12.668, 8.209, 12.142]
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
  instance: ladder_d8_k1_w2.5_s0
  seed: 0
  variation: {n_drones: 8, targets_per_drone: 2, towers: 1, obstacles: 0, tightness: 2.5, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: c143d423b62890325493ee687aa5a943835591953c5dc3e4771c1e145caf9306
