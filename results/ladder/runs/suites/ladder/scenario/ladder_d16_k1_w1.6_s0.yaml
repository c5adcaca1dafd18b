# ladder instance ladder_d16_k1_w1.6_s0: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d16_k1_w1.6_s0
description: 'generated power line: 1 tower(s), 16 drones, 32 targets, 0 extra obstacles, homes perimeter, seed 0, T = 1.6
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
    lo: [10.722, 9.643, 5.0]
    hi: [12.722, 11.643, 7.0]
- name: tr2
  box:
    lo: [8.177, 12.501, 5.0]
    hi: [10.177, 14.501, 7.0]
- name: tr3
  box:
    lo: [4.357, 12.722, 5.0]
    hi: [6.357, 14.722, 7.0]
- name: tr4
  box:
    lo: [1.499, 10.177, 5.0]
    hi: [3.499, 12.177, 7.0]
- name: tr5
  box:
    lo: [1.278, 6.357, 5.0]
    hi: [3.278, 8.357, 7.0]
- name: tr6
  box:
    lo: [3.823, 3.499, 5.0]
    hi: [5.823, 5.499, 7.0]
- name: tr7
  box:
    lo: [7.643, 3.278, 5.0]
    hi: [9.643, 5.278, 7.0]
- name: tr8
  box:
    lo: [10.501, 5.823, 5.0]
    hi: [12.501, 7.823, 7.0]
- name: tr9
  box:
    lo: [9.734, 11.325, 9.667]
    hi: [11.734, 13.325, 11.667]
- name: tr10
  box:
    lo: [6.289, 12.992, 9.667]
    hi: [8.289, 14.992, 11.667]
- name: tr11
  box:
    lo: [2.675, 11.734, 9.667]
    hi: [4.675, 13.734, 11.667]
- name: tr12
  box:
    lo: [1.008, 8.289, 9.667]
    hi: [3.008, 10.289, 11.667]
- name: tr13
  box:
    lo: [2.266, 4.675, 9.667]
    hi: [4.266, 6.675, 11.667]
- name: tr14
  box:
    lo: [5.711, 3.008, 9.667]
    hi: [7.711, 5.008, 11.667]
- name: tr15
  box:
    lo: [9.325, 4.266, 9.667]
    hi: [11.325, 6.266, 11.667]
- name: tr16
  box:
    lo: [10.992, 7.711, 9.667]
    hi: [12.992, 9.711, 11.667]
- name: tr17
  box:
    lo: [10.722, 9.643, 14.333]
    hi: [12.722, 11.643, 16.333]
- name: tr18
  box:
    lo: [8.177, 12.501, 14.333]
    hi: [10.177, 14.501, 16.333]
- name: tr19
  box:
    lo: [4.357, 12.722, 14.333]
    hi: [6.357, 14.722, 16.333]
- name: tr20
  box:
    lo: [1.499, 10.177, 14.333]
    hi: [3.499, 12.177, 16.333]
- name: tr21
  box:
    lo: [1.278, 6.357, 14.333]
    hi: [3.278, 8.357, 16.333]
- name: tr22
  box:
    lo: [3.823, 3.499, 14.333]
    hi: [5.823, 5.499, 16.333]
- name: tr23
  box:
    lo: [7.643, 3.278, 14.333]
    hi: [9.643, 5.278, 16.333]
- name: tr24
  box:
    lo: [10.501, 5.823, 14.333]
    hi: [12.501, 7.823, 16.333]
- name: tr25
  box:
    lo: [9.734, 11.325, 19.0]
    hi: [11.734, 13.325, 21.0]
- name: tr26
  box:
    lo: [6.289, 12.992, 19.0]
    hi: [8.289, 14.992, 21.0]
- name: tr27
  box:
    lo: [2.675, 11.734, 19.0]
    hi: [4.675, 13.734, 21.0]
- name: tr28
  box:
    lo: [1.008, 8.289, 19.0]
    hi: [3.008, 10.289, 21.0]
- name: tr29
  box:
    lo: [2.266, 4.675, 19.0]
    hi: [4.266, 6.675, 21.0]
- name: tr30
  box:
    lo: [5.711, 3.008, 19.0]
    hi: [7.711, 5.008, 21.0]
- name: tr31
  box:
    lo: [9.325, 4.266, 19.0]
    hi: [11.325, 6.266, 21.0]
- name: tr32
  box:
    lo: [10.992, 7.711, 19.0]
    hi: [12.992, 9.711, 21.0]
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
  instance: ladder_d16_k1_w1.6_s0
  seed: 0
  variation: {n_drones: 16, targets_per_drone: 2, towers: 1, obstacles: 0, tightness: 1.6, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: b16c78cafa6ba443e4abda916a1f1be158a64047d16b2fb634eb55ecfb1d10fd
