# ladder instance ladder_d4_k1_o4_w1.6_hblock_s0: made by python -m towerbench.suite make (towerbench.scenarios.line.tower_line version 1); the manifest holds its SHA-256
_target_: towerbench.scenarios.build_scenario
name: ladder_d4_k1_o4_w1.6_hblock_s0
description: 'generated power line: 1 tower(s), 4 drones, 8 targets, 4 extra obstacles, homes block, seed 0, T = 1.6 x T_est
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
    lo: [7.161, 15.195, 0.0]
    hi: [8.161, 16.195, 10.385]
- name: mast2
  box:
    lo: [4.409, 15.036, 0.0]
    hi: [5.409, 16.036, 8.317]
- name: mast3
  box:
    lo: [1.581, 15.237, 0.0]
    hi: [2.581, 16.237, 11.447]
- name: mast4
  box:
    lo: [9.734, 15.112, 0.0]
    hi: [10.734, 16.112, 6.303]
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
  instance: ladder_d4_k1_o4_w1.6_hblock_s0
  seed: 0
  variation: {n_drones: 4, targets_per_drone: 2, towers: 1, obstacles: 4, tightness: 1.6, homes: block, T: 60.0, spacing_m: 20.0}
  scenario_json_sha256: 8c103a166206d1fe3974fe9b7835c2afd176db85ef49805ce2a54ff1c4637a4c
