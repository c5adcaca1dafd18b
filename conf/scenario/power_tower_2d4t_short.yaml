# power_tower_2d4t with a reduced horizon (T = 36 s instead of 60 s): the same geometry and
# mission structure, windows scaled to [0, T/3], [T/3, 2T/3], [2T/3, T]. Used by the
# end-to-end tests and the smoke sweep; not a paper scenario.
defaults:
  - power_tower_2d4t
  - _self_
name: power_tower_2d4t_short
description: "power_tower_2d4t with T = 36 s (tests and smoke runs)"
params:
  T: 36.0
targets:
  - {name: tr1, drone: 1, window_s: [0.0, 12.0], box: {lo: [6.0, 3.0, 19.5], hi: [8.0, 5.0, 21.5]}}
  - {name: tr3, drone: 1, window_s: [12.0, 24.0], box: {lo: [1.5, 8.0, 16.0], hi: [3.5, 10.0, 18.0]}}
  - {name: tr2, drone: 2, window_s: [0.0, 12.0], box: {lo: [6.0, 13.0, 19.5], hi: [8.0, 15.0, 21.5]}}
  - {name: tr4, drone: 2, window_s: [12.0, 24.0], box: {lo: [10.5, 8.0, 16.0], hi: [12.5, 10.0, 18.0]}}
homes:
  - {name: home1, drone: 1, start: [2.0, 2.0, 1.0], window_s: [24.0, 36.0], box: {lo: [1.0, 1.0, 0.0], hi: [3.0, 3.0, 2.0]}}
  - {name: home2, drone: 2, start: [12.0, 16.0, 1.0], window_s: [24.0, 36.0], box: {lo: [11.0, 15.0, 0.0], hi: [13.0, 17.0, 2.0]}}
# The mission in the mission language (towerbench/stl/parse.py): named conjuncts. safe(dK) is
# in(workspace, dK) & out(every obstacle, dK); in(tr1) means tr1's cluster drone. The windows
# above (window_s) seed the initial guess and the figures; this text is what is planned and judged.
mission:
  safe_d1: "G[0,36](safe(d1))"
  reach_tr1: "F[0,11](G[0,1](in(tr1)))"
  reach_tr3: "F[12,23](G[0,1](in(tr3)))"
  home_d1: "F[24,36](in(home1))"
  safe_d2: "G[0,36](safe(d2))"
  reach_tr2: "F[0,11](G[0,1](in(tr2)))"
  reach_tr4: "F[12,23](G[0,1](in(tr4)))"
  home_d2: "F[24,36](in(home2))"
  sep_d1_d2: "G[0,36](dist(d1, d2) >= 3)"
