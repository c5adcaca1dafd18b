# ladder instance ladder_d16_k1_w1.6_s1: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d16_k1_w1.6_s1
description: 'generated power line: 1 tower(s), 16 drones, 32 targets, 0 extra obstacles, homes perimeter, seed 1, T = 1.6
  x T_est (25.5 s)'
params: {Ts: 0.05, T: 41.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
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
    lo: [9.057, 11.956, 5.0]
    hi: [11.057, 13.956, 7.0]
- name: tr2
  box:
    lo: [5.364, 12.959, 5.0]
    hi: [7.364, 14.959, 7.0]
- name: tr3
  box:
    lo: [2.044, 11.057, 5.0]
    hi: [4.044, 13.057, 7.0]
- name: tr4
  box:
    lo: [1.041, 7.364, 5.0]
    hi: [3.041, 9.364, 7.0]
- name: tr5
  box:
    lo: [2.943, 4.044, 5.0]
    hi: [4.943, 6.044, 7.0]
- name: tr6
  box:
    lo: [6.636, 3.041, 5.0]
    hi: [8.636, 5.041, 7.0]
- name: tr7
  box:
    lo: [9.956, 4.943, 5.0]
    hi: [11.956, 6.943, 7.0]
- name: tr8
  box:
    lo: [10.959, 8.636, 5.0]
    hi: [12.959, 10.636, 7.0]
- name: tr9
  box:
    lo: [7.311, 12.825, 9.667]
    hi: [9.311, 14.825, 11.667]
- name: tr10
  box:
    lo: [3.515, 12.339, 9.667]
    hi: [5.515, 14.339, 11.667]
- name: tr11
  box:
    lo: [1.175, 9.311, 9.667]
    hi: [3.175, 11.311, 11.667]
- name: tr12
  box:
    lo: [1.661, 5.515, 9.667]
    hi: [3.661, 7.515, 11.667]
- name: tr13
  box:
    lo: [4.689, 3.175, 9.667]
    hi: [6.689, 5.175, 11.667]
- name: tr14
  box:
    lo: [8.485, 3.661, 9.667]
    hi: [10.485, 5.661, 11.667]
- name: tr15
  box:
    lo: [10.825, 6.689, 9.667]
    hi: [12.825, 8.689, 11.667]
- name: tr16
  box:
    lo: [10.339, 10.485, 9.667]
    hi: [12.339, 12.485, 11.667]
- name: tr17
  box:
    lo: [9.057, 11.956, 14.333]
    hi: [11.057, 13.956, 16.333]
- name: tr18
  box:
    lo: [5.364, 12.959, 14.333]
    hi: [7.364, 14.959, 16.333]
- name: tr19
  box:
    lo: [2.044, 11.057, 14.333]
    hi: [4.044, 13.057, 16.333]
- name: tr20
  box:
    lo: [1.041, 7.364, 14.333]
    hi: [3.041, 9.364, 16.333]
- name: tr21
  box:
    lo: [2.943, 4.044, 14.333]
    hi: [4.943, 6.044, 16.333]
- name: tr22
  box:
    lo: [6.636, 3.041, 14.333]
    hi: [8.636, 5.041, 16.333]
- name: tr23
  box:
    lo: [9.956, 4.943, 14.333]
    hi: [11.956, 6.943, 16.333]
- name: tr24
  box:
    lo: [10.959, 8.636, 14.333]
    hi: [12.959, 10.636, 16.333]
- name: tr25
  box:
    lo: [7.311, 12.825, 19.0]
    hi: [9.311, 14.825, 21.0]
- name: tr26
  box:
    lo: [3.515, 12.339, 19.0]
    hi: [5.515, 14.339, 21.0]
- name: tr27
  box:
    lo: [1.175, 9.311, 19.0]
    hi: [3.175, 11.311, 21.0]
- name: tr28
  box:
    lo: [1.661, 5.515, 19.0]
    hi: [3.661, 7.515, 21.0]
- name: tr29
  box:
    lo: [4.689, 3.175, 19.0]
    hi: [6.689, 5.175, 21.0]
- name: tr30
  box:
    lo: [8.485, 3.661, 19.0]
    hi: [10.485, 5.661, 21.0]
- name: tr31
  box:
    lo: [10.825, 6.689, 19.0]
    hi: [12.825, 8.689, 21.0]
- name: tr32
  box:
    lo: [10.339, 10.485, 19.0]
    hi: [12.339, 12.485, 21.0]
homes:
- name: home1
  start: [1.0, 1.0, 1.0]
  box:
    lo: [0.25, 0.25, 0.0]
    hi: [1.75, 1.75, 2.0]
- name: home2
  start: [5.0, 1.0, 1.0]
  box:
    lo: [4.25, 0.25, 0.0]
    hi: [5.75, 1.75, 2.0]
- name: home3
  start: [9.0, 1.0, 1.0]
  box:
    lo: [8.25, 0.25, 0.0]
    hi: [9.75, 1.75, 2.0]
- name: home4
  start: [13.0, 1.0, 1.0]
  box:
    lo: [12.25, 0.25, 0.0]
    hi: [13.75, 1.75, 2.0]
- name: home5
  start: [13.0, 4.2, 1.0]
  box:
    lo: [12.25, 3.45, 0.0]
    hi: [13.75, 4.95, 2.0]
- name: home6
  start: [13.0, 7.4, 1.0]
  box:
    lo: [12.25, 6.65, 0.0]
    hi: [13.75, 8.15, 2.0]
- name: home7
  start: [13.0, 10.6, 1.0]
  box:
    lo: [12.25, 9.85, 0.0]
    hi: [13.75, 11.35, 2.0]
- name: home8
  start: [13.0, 13.8, 1.0]
  box:
    lo: [12.25, 13.05, 0.0]
    hi: [13.75, 14.55, 2.0]
- name: home9
  start: [13.0, 17.0, 1.0]
  box:
    lo: [12.25, 16.25, 0.0]
    hi: [13.75, 17.75, 2.0]
- name: home10
  start: [9.0, 17.0, 1.0]
  box:
    lo: [8.25, 16.25, 0.0]
    hi: [9.75, 17.75, 2.0]
- name: home11
  start: [5.0, 17.0, 1.0]
  box:
    lo: [4.25, 16.25, 0.0]
    hi: [5.75, 17.75, 2.0]
- name: home12
  start: [1.0, 17.0, 1.0]
  box:
    lo: [0.25, 16.25, 0.0]
    hi: [1.75, 17.75, 2.0]
- name: home13
  start: [1.0, 13.8, 1.0]
  box:
    lo: [0.25, 13.05, 0.0]
    hi: [1.75, 14.55, 2.0]
- name: home14
  start: [1.0, 10.6, 1.0]
  box:
    lo: [0.25, 9.85, 0.0]
    hi: [1.75, 11.35, 2.0]
- name: home15
  start: [1.0, 7.4, 1.0]
  box:
    lo: [0.25, 6.65, 0.0]
    hi: [1.75, 8.15, 2.0]
- name: home16
  start: [1.0, 4.2, 1.0]
  box:
    lo: [0.25, 3.45, 0.0]
    hi: [1.75, 4.95, 2.0]
allocation: balanced
window_grid_s: 0.5
suite:
  name: ladder
  instance: ladder_d16_k1_w1.6_s1
  seed: 1
  variation: {n_drones: 16, targets_per_drone: 2, towers: 1, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 615be947600436e805fd46b7ece8c839df5ed902564df6bb66863c073ee479d3
