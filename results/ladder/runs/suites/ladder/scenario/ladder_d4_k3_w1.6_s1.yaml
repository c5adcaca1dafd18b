# ladder instance ladder_d4_k3_w1.6_s1: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d4_k3_w1.6_s1
description: 'generated power line: 3 tower(s), 4 drones, 8 targets, 0 extra obstacles, homes perimeter, seed 1, T = 1.6 x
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
    lo: [28.345, 3.584, 11.91]
    hi: [30.345, 5.584, 13.91]
- name: tr5
  box:
    lo: [21.241, 6.467, 7.331]
    hi: [23.241, 8.467, 9.331]
- name: tr6
  box:
    lo: [23.599, 12.386, 16.461]
    hi: [25.599, 14.386, 18.461]
- name: tr7
  box:
    lo: [44.36, 12.723, 12.442]
    hi: [46.36, 14.723, 14.442]
- name: tr8
  box:
    lo: [49.329, 11.731, 11.837]
    hi: [51.329, 13.731, 13.837]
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
  instance: ladder_d4_k3_w1.6_s1
  seed: 1
  variation: {n_drones: 4, targets_per_drone: 2, towers: 3, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 8334b3dca7ba9f11ee3d2c3d9fa6fa6faaa8af5f37e5e3ba2ec2c18228ec2399
