# ladder instance ladder_d8_k1_w2.5_s1: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d8_k1_w2.5_s1
description: 'generated power line: 1 tower(s), 8 drones, 16 targets, 0 extra obstacles, homes perimeter, seed 1, T = 2.5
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
- name: tr9
  box:
    lo: [2.431, 4.498, 16.32]
    hi: [4.431, 6.498, 18.32]
- name: tr10
  box:
    lo: [7.802, 12.664, 7.979]
    hi: [9.802, 14.664, 9.979]
- name: tr11
  box:
    lo: [7.695, 3.296, 18.564]
    hi: [9.695, 5.296, 20.564]
- name: tr12
  box:
    lo: [3.33, 3.772, 9.947]
    hi: [5.33, 5.772, 11.947]
- name: tr13
  box:
    lo: [8.444, 3.638, 7.753]
    hi: [10.444, 5.638, 9.753]
- name: tr14
  box:
    lo: [2.025, 11.033, 7.07]
    hi: [4.025, 13.033, 9.07]
- name: tr15
  box:
    lo: [10.999, 7.879, 9.919]
    hi: [12.999, 9.879, 11.919]
- name: tr16
  box:
    lo: [1.261, 9.593, 11.412]
    hi: [3.261, 11.593, 13.412]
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
  instance: ladder_d8_k1_w2.5_s1
  seed: 1
  variation: {n_drones: 8, targets_per_drone: 2, towers: 1, obstacles: 0, tightness: 2.5, homes: perimeter, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: a3264bf2120422e09db70867b97681a2e57fc78decdf591768bc4445289b5c54
