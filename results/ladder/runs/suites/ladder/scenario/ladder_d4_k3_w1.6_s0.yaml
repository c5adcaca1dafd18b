# ladder instance ladder_d4_k3_w1.6_s0: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d4_k3_w1.6_s0
description: 'generated power line: 3 tower(s), 4 drones, 8 targets, 0 extra obstacles, homes perimeter, seed 0, T = 1.6 x
  T_est (25.5 s)'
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
    lo: [22.081, 4.895, 15.754]
    hi: [24.081, 6.895, 17.754]
- name: tr5
  box:
    lo: [28.01, 3.422, 7.033]
    hi: [30.01, 5.422, 9.033]
- name: tr6
  box:
    lo: [29.263, 4.212, 13.498]
    hi: [31.263, 6.212, 15.498]
- name: tr7
  box:
    lo: [44.464, 12.758, 12.072]
    hi: [46.464, 14.758, 14.072]
- name: tr8
  box:
    lo: [50.921, 8.885, 8.491]
    hi: [52.921, 10.885, 10.491]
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
  instance: ladder_d4_k3_w1.6_s0
  seed: 0
  variation: {n_drones: 4, targets_per_drone: 2, towers: 3, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 2286af1dcf97e7738c6e24eed0146f1dd0357eb3fc0f74c62359183b8d05316a
