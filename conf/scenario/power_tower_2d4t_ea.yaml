# The energy-aware case of Silano et al. (Sec. V-B, Figs. 5, 7, 11; Table I, EA column):
# the power-tower scene with T = 110 s. Windows follow the stated mission on the Ts grid:
# targets inside [0, 73.5] (2T/3 = 73.33 is off the 0.05 s grid), two per drone in order,
# then home inside [73.5, 110].
defaults:
  - power_tower_2d4t
  - _self_
name: power_tower_2d4t_ea
description: "power tower, 2 drones, 4 targets, T = 110 s (paper's energy-aware case)"
params:
  T: 110.0
targets:
  - {name: tr1, drone: 1, window_s: [0.0, 36.5], box: {lo: [6.0, 3.0, 19.5], hi: [8.0, 5.0, 21.5]}}
  - {name: tr3, drone: 1, window_s: [36.5, 73.5], box: {lo: [1.5, 8.0, 16.0], hi: [3.5, 10.0, 18.0]}}
  - {name: tr2, drone: 2, window_s: [0.0, 36.5], box: {lo: [6.0, 13.0, 19.5], hi: [8.0, 15.0, 21.5]}}
  - {name: tr4, drone: 2, window_s: [36.5, 73.5], box: {lo: [10.5, 8.0, 16.0], hi: [12.5, 10.0, 18.0]}}
homes:
  - {name: home1, drone: 1, start: [2.0, 2.0, 1.0], window_s: [73.5, 110.0], box: {lo: [1.0, 1.0, 0.0], hi: [3.0, 3.0, 2.0]}}
  - {name: home2, drone: 2, start: [12.0, 16.0, 1.0], window_s: [73.5, 110.0], box: {lo: [11.0, 15.0, 0.0], hi: [13.0, 17.0, 2.0]}}
# The mission in the mission language (towerbench/stl/parse.py): named conjuncts. safe(dK) is
# in(workspace, dK) & out(every obstacle, dK); in(tr1) means tr1's cluster drone. The windows
# above (window_s) seed the initial guess and the figures; this text is what is planned and judged.
mission:
  safe_d1: "G[0,110](safe(d1))"
  reach_tr1: "F[0,35.5](G[0,1](in(tr1)))"
  reach_tr3: "F[36.5,72.5](G[0,1](in(tr3)))"
  home_d1: "F[73.5,110](in(home1))"
  safe_d2: "G[0,110](safe(d2))"
  reach_tr2: "F[0,35.5](G[0,1](in(tr2)))"
  reach_tr4: "F[36.5,72.5](G[0,1](in(tr4)))"
  home_d2: "F[73.5,110](in(home2))"
  sep_d1_d2: "G[0,110](dist(d1, d2) >= 3)"
