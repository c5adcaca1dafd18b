# A small, fast scenario for the flight tests: 2 drones, one target each, a block between them.
_target_: towerbench.scenarios.build_scenario
name: mini_flight
description: "2 drones, 2 targets, 1 block; T = 12 s (tests)"
params: {Ts: 0.05, T: 12.0, v_max: 3.0, a_max: 3.0, delta_min: 3.0, c: 5.0, dwell_s: 1.0}
workspace:
  box: {lo: [0.0, 0.0, 0.0], hi: [10.0, 10.0, 6.0]}
obstacles:
  - name: block
    box: {lo: [4.0, 4.0, 0.0], hi: [6.0, 6.0, 6.0]}
targets:
  - {name: t1, drone: 1, window_s: [0.0, 8.0], box: {lo: [0.5, 6.5, 1.0], hi: [2.5, 8.5, 3.0]}}
  - {name: t2, drone: 2, window_s: [0.0, 8.0], box: {lo: [7.5, 1.5, 1.0], hi: [9.5, 3.5, 3.0]}}
homes:
  - {name: home1, drone: 1, start: [1.5, 1.5, 1.0], box: {lo: [0.5, 0.5, 0.0], hi: [2.5, 2.5, 2.0]}}
  - {name: home2, drone: 2, start: [8.5, 8.5, 1.0], box: {lo: [7.5, 7.5, 0.0], hi: [9.5, 9.5, 2.0]}}
