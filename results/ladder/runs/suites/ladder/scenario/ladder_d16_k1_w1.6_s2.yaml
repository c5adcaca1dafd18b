# ladder instance ladder_d16_k1_w1.6_s2: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d16_k1_w1.6_s2
description: 'generated power line: 1 tower(s), 16 drones, 32 targets, 0 extra obstacles, homes perimeter, seed 2, T = 1.6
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
    lo: [6.293, 3.009, 5.0]
    hi: [8.293, 5.009, 7.0]
- name: tr2
  box:
    lo: [9.736, 4.678, 5.0]
    hi: [11.736, 6.678, 7.0]
- name: tr3
  box:
    lo: [10.991, 8.293, 5.0]
    hi: [12.991, 10.293, 7.0]
- name: tr4
  box:
    lo: [9.322, 11.736, 5.0]
    hi: [11.322, 13.736, 7.0]
- name: tr5
  box:
    lo: [5.707, 12.991, 5.0]
    hi: [7.707, 14.991, 7.0]
- name: tr6
  box:
    lo: [2.264, 11.322, 5.0]
    hi: [4.264, 13.322, 7.0]
- name: tr7
  box:
    lo: [1.009, 7.707, 5.0]
    hi: [3.009, 9.707, 7.0]
- name: tr8
  box:
    lo: [2.678, 4.264, 5.0]
    hi: [4.678, 6.264, 7.0]
- name: tr9
  box:
    lo: [8.181, 3.501, 9.667]
    hi: [10.181, 5.501, 11.667]
- name: tr10
  box:
    lo: [10.724, 6.36, 9.667]
    hi: [12.724, 8.36, 11.667]
- name: tr11
  box:
    lo: [10.499, 10.181, 9.667]
    hi: [12.499, 12.181, 11.667]
- name: tr12
  box:
    lo: [7.64, 12.724, 9.667]
    hi: [9.64, 14.724, 11.667]
- name: tr13
  box:
    lo: [3.819, 12.499, 9.667]
    hi: [5.819, 14.499, 11.667]
- name: tr14
  box:
    lo: [1.276, 9.64, 9.667]
    hi: [3.276, 11.64, 11.667]
- name: tr15
  box:
    lo: [1.501, 5.819, 9.667]
    hi: [3.501, 7.819, 11.667]
- name: tr16
  box:
    lo: [4.36, 3.276, 9.667]
    hi: [6.36, 5.276, 11.667]
- name: tr17
  box:
    lo: [6.293, 3.009, 14.333]
    hi: [8.293, 5.009, 16.333]
- name: tr18
  box:
    lo: [9.736, 4.678, 14.333]
    hi: [11.736, 6.678, 16.333]
- name: tr19
  box:
    lo: [10.991, 8.293, 14.333]
    hi: [12.991, 10.293, 16.333]
- name: tr20
  box:
    lo: [9.322, 11.736, 14.333]
    hi: [11.322, 13.736, 16.333]
- name: tr21
  box:
    lo: [5.707, 12.991, 14.333]
    hi: [7.707, 14.991, 16.333]
- name: tr22
  box:
    lo: [2.264, 11.322, 14.333]
    hi: [4.264, 13.322, 16.333]
- name: tr23
  box:
    lo: [1.009, 7.707, 14.333]
    hi: [3.009, 9.707, 16.333]
- name: tr24
  box:
    lo: [2.678, 4.264, 14.333]
    hi: [4.678, 6.264, 16.333]
- name: tr25
  box:
    lo: [8.181, 3.501, 19.0]
    hi: [10.181, 5.501, 21.0]
- name: tr26
  box:
    lo: [10.724, 6.36, 19.0]
    hi: [12.724, 8.36, 21.0]
- name: tr27
  box:
    lo: [10.499, 10.181, 19.0]
    hi: [12.499, 12.181, 21.0]
- name: tr28
  box:
    lo: [7.64, 12.724, 19.0]
    hi: [9.64, 14.724, 21.0]
- name: tr29
  box:
    lo: [3.819, 12.499, 19.0]
    hi: [5.819, 14.499, 21.0]
- name: tr30
  box:
    lo: [1.276, 9.64, 19.0]
    hi: [3.276, 11.64, 21.0]
- name: tr31
  box:
    lo: [1.501, 5.819, 19.0]
    hi: [3.501, 7.819, 21.0]
- name: tr32
  box:
    lo: [4.36, 3.276, 19.0]
    hi: [6.36, 5.276, 21.0]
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
  instance: ladder_d16_k1_w1.6_s2
  seed: 2
  variation: {n_drones: 16, targets_per_drone: 2, towers: 1, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: fb9072bfd5a2a7f3fc80cb18a101becdb051062bbadeeda132630826de4ad0ff
