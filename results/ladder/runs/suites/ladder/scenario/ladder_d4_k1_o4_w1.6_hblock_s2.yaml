# ladder instance ladder_d4_k1_o4_w1.6_hblock_s2: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d4_k1_o4_w1.6_hblock_s2
description: 'generated power line: 1 tower(s), 4 drones, 8 targets, 4 extra obstacles, homes block, seed 2, T = 1.6 x T_est
  (22.5 s)'
params: {Ts: 0.05, T: 37.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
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
- name: mast1
  box:
    lo: [7.476, 15.346, 0.0]
    hi: [8.476, 16.346, 8.596]
- name: mast2
  box:
    lo: [11.371, 15.396, 0.0]
    hi: [12.371, 16.396, 11.62]
- name: mast3
  box:
    lo: [2.641, 15.447, 0.0]
    hi: [3.641, 16.447, 6.027]
- name: mast4
  box:
    lo: [9.189, 1.58, 0.0]
    hi: [10.189, 2.58, 6.586]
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
    lo: [10.896, 6.984, 15.197]
    hi: [12.896, 8.984, 17.197]
- name: tr8
  box:
    lo: [2.115, 11.148, 9.247]
    hi: [4.115, 13.148, 11.247]
homes:
- name: home1
  start: [1.5, 1.5, 1.0]
  box:
    lo: [0.75, 0.75, 0.0]
    hi: [2.25, 2.25, 2.0]
- name: home2
  start: [1.5, 4.7, 1.0]
  box:
    lo: [0.75, 3.95, 0.0]
    hi: [2.25, 5.45, 2.0]
- name: home3
  start: [4.7, 1.5, 1.0]
  box:
    lo: [3.95, 0.75, 0.0]
    hi: [5.45, 2.25, 2.0]
- name: home4
  start: [4.7, 4.7, 1.0]
  box:
    lo: [3.95, 3.95, 0.0]
    hi: [5.45, 5.45, 2.0]
allocation: balanced
window_grid_s: 0.5
suite:
  name: ladder
  instance: ladder_d4_k1_o4_w1.6_hblock_s2
  seed: 2
  variation: {n_drones: 4, targets_per_drone: 2, towers: 1, obstacles: 4, tightness: 1.6, homes: block, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 0ad19db0cd1dd44224b0830484c78fc6171e598806d6ef081aa3eaa6836fbb97
