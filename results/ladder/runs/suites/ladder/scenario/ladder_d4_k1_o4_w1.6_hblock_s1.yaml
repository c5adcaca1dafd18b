# ladder instance ladder_d4_k1_o4_w1.6_hblock_s1: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d4_k1_o4_w1.6_hblock_s1
description: 'generated power line: 1 tower(s), 4 drones, 8 targets, 4 extra obstacles, homes block, seed 1, T = 1.6 x T_est
  (25.5 s)'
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
- name: mast1
  box:
    lo: [3.463, 15.446, 0.0]
    hi: [4.463, 16.446, 9.262]
- name: mast2
  box:
    lo: [10.55, 1.736, 0.0]
    hi: [11.55, 2.736, 7.256]
- name: mast3
  box:
    lo: [11.16, 15.393, 0.0]
    hi: [12.16, 16.393, 11.668]
- name: mast4
  box:
    lo: [6.068, 15.319, 0.0]
    hi: [7.068, 16.319, 6.781]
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
    lo: [9.329, 11.731, 11.837]
    hi: [11.329, 13.731, 13.837]
- name: tr8
  box:
    lo: [10.856, 6.807, 15.697]
    hi: [12.856, 8.807, 17.697]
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
  instance: ladder_d4_k1_o4_w1.6_hblock_s1
  seed: 1
  variation: {n_drones: 4, targets_per_drone: 2, towers: 1, obstacles: 4, tightness: 1.6, homes: block, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: eeded756eb522ed8988f6dc826c3dfe7e7161ebd4171e6a2b99aaca4b62d6539
