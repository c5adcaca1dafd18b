# Power-tower inspection, case A of Silano et al. (RA-L 2021, Fig. 3): 2 drones, 4 targets.
# Exact coordinates are not published; these are ours, fixed, and every number in our
# tables depends on them. Table I parameters (PT column).
#
# Mission (stated mission of Sec. V-A; eq. (5) as printed conjoins "in tr1" and "in tr3" at
# one instant and cannot be satisfied). For each drone d:
#   G[0,T](in(workspace) & out(every obstacle))
#   & F[a_k, b_k - dwell](G[0,dwell](in(target_k)))   for each target k of d's cluster,
#                                                      windows in navigation order
#   & F[2T/3, T](in(home_d))
# and for each pair: G[0,T](dist(d_i, d_j) >= delta_min).
# Differences from eq. (5): targets get their own consecutive windows inside [0, 2T/3]
# (tr1 then tr3 for drone 1, tr2 then tr4 for drone 2), which encodes the navigation order
# and lets the regions be disjoint; a dwell of dwell_s seconds models image collection; the
# return home is F[2T/3, T] instead of an until.
_target_: towerbench.scenarios.build_scenario
name: power_tower_2d4t
description: "2 drones, 4 targets around a 20 m observation tower (paper Fig. 3)"
params:
  Ts: 0.05
  T: 60.0
  v_max: 3.0
  a_max: 3.0
  delta_min: 3.0
  c: 5.0
  dwell_s: 1.0
workspace:
  box: {lo: [0.0, 0.0, 0.0], hi: [14.0, 18.0, 23.0]}
obstacles:
  - name: tower          # 20 m high, radius 3 m: an octagonal prism circumscribing the cylinder
    prism: {center: [7.0, 9.0], apothem: 3.0, sides: 8, z: [0.0, 20.0]}
  - name: camera         # on top of the tower
    box: {lo: [6.0, 8.0, 20.0], hi: [8.0, 10.0, 21.5]}
  - name: light_w
    box: {lo: [4.5, 8.5, 20.0], hi: [5.5, 9.5, 20.8]}
  - name: light_e
    box: {lo: [8.5, 8.5, 20.0], hi: [9.5, 9.5, 20.8]}
  - name: mast           # a lighting mast between home 1 and the tower
    box: {lo: [3.0, 3.5, 0.0], hi: [4.0, 4.5, 12.0]}
  - name: shed
    box: {lo: [9.5, 12.5, 0.0], hi: [12.5, 14.0, 4.0]}
targets:
  - {name: tr1, drone: 1, window_s: [0.0, 20.0], box: {lo: [6.0, 3.0, 19.5], hi: [8.0, 5.0, 21.5]}}
  - {name: tr3, drone: 1, window_s: [20.0, 40.0], box: {lo: [1.5, 8.0, 16.0], hi: [3.5, 10.0, 18.0]}}
  - {name: tr2, drone: 2, window_s: [0.0, 20.0], box: {lo: [6.0, 13.0, 19.5], hi: [8.0, 15.0, 21.5]}}
  - {name: tr4, drone: 2, window_s: [20.0, 40.0], box: {lo: [10.5, 8.0, 16.0], hi: [12.5, 10.0, 18.0]}}
homes:
  - {name: home1, drone: 1, start: [2.0, 2.0, 1.0], window_s: [40.0, 60.0], box: {lo: [1.0, 1.0, 0.0], hi: [3.0, 3.0, 2.0]}}
  - {name: home2, drone: 2, start: [12.0, 16.0, 1.0], window_s: [40.0, 60.0], box: {lo: [11.0, 15.0, 0.0], hi: [13.0, 17.0, 2.0]}}
# The mission in the mission language (towerbench/stl/parse.py): named conjuncts. safe(dK) is
# in(workspace, dK) & out(every obstacle, dK); in(tr1) means tr1's cluster drone. The windows
# above (window_s) seed the initial guess and the figures; this text is what is planned and judged.
mission:
  safe_d1: "G[0,60](safe(d1))"
  reach_tr1: "F[0,19](G[0,1](in(tr1)))"
  reach_tr3: "F[20,39](G[0,1](in(tr3)))"
  home_d1: "F[40,60](in(home1))"
  safe_d2: "G[0,60](safe(d2))"
  reach_tr2: "F[0,19](G[0,1](in(tr2)))"
  reach_tr4: "F[20,39](G[0,1](in(tr4)))"
  home_d2: "F[40,60](in(home2))"
  sep_d1_d2: "G[0,60](dist(d1, d2) >= 3)"
