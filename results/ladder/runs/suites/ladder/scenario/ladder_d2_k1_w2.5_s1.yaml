# ladder instance ladder_d2_k1_w2.5_s1: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d2_k1_w2.5_s1
description: 'generated power line: 1 tower(s), 2 drones, 4 targets, 0 extra obstacles, homes perimeter, seed 1, T = 2.5 x
  T_est (20.3 s)'
params: {Ts: 0.05, T: 51.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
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
homes:
- name: home1
  start: [12.0, 4.0, 1.0]
  box:
    lo: [11.25, 3.25, 0.0]
    hi: [12.75, 4.75, 2.0]
- name: home2
  start: [2.0, 14.0, 1.0]
  box:
    lo: [1.25, 13.25, 0.0]
    hi: [2.75, 14.75, 2.0]
allocation: balanced
window_grid_s: 0.5
suite:
  name: ladder
  instance: ladder_d2_k1_w2.5_s1
  seed: 1
  variation: {n_drones: 2, targets_per_drone: 2, towers: 1, obstacles: 0, tightness: 2.5, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 9e9f8636b2999cebd2ae63ffce268de0b3cb86ef6dfdd247d59067b29461115d
