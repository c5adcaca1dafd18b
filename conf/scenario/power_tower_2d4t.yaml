# Power-tower inspection, case A of Silano et al. (RA-L 2021, Fig. 3): 2 drones, 4 targets.
# Exact coordinates are not published; these are ours, fixed, and every number in our
# tables depends on them. Table I parameters (PT column).
#
# One source of truth: the mission is not written here. It is generated from the targets,
# homes, allocation and params (Scenario.stated_mission_text), so T, delta_min and dwell_s
# are stated once, and a variant (power_tower_2d4t_short: T = 36 s) is a params override.
#
# The paper's text (Sec. V-A): "reach target regions within the time interval [0, 2T/3]
# while staying within the workspace, avoiding possible collisions with the power tower and
# the obstacles along the path, and maintaining a safe distance (delta_min) between drones.
# The mission ends with the drones returning to the initial position within the time
# interval [2T/3, T]." Generated, for each drone d:
#   G[0,T](in(workspace) & out(every obstacle))
#   & F[a_k, b_k - dwell_s](G[0,dwell_s](in(target_k)))   for each target k of d's cluster,
#                                                          windows in navigation order
#   & G[b,T](in(home_d))          b = 2T/3 + 3 (T - 2T/3) / 4 = 11T/12 on a 0.5 s grid (55 s)
# and for each pair: G[0,T](dist(d_i, d_j) >= delta_min).
# Departures from that text and from eq. (5) (which conjoins "in tr1" and "in tr3" at one
# instant and cannot be satisfied):
# - the targets of a cluster get their own consecutive windows inside [0, 2T/3] (tr1 then
#   tr3 for drone 1, tr2 then tr4 for drone 2: allocation "paper"), which encodes the
#   navigation order and lets the regions be disjoint;
# - a dwell of dwell_s seconds inside a target models image collection;
# - "returning to the initial position within [2T/3, T]" is being back inside the home region
#   (a 2 m box around the start) by 11T/12 and inside it from then until T, so a drone may not
#   touch home and leave. A return at any time in [2T/3, T] followed by a stay until T has no
#   fixed-interval STL form: the disjunction of G[t,T](in(home)) over t equals its weakest term,
#   "inside at T", and adding "outside before t" caps the robustness at the few centimetres a
#   drone moves in one Ts step across the boundary. "At rest" is not a position predicate: the
#   STL planners end with v = a = 0 (method.rest_at_end), and the row's end_speed_mps reports
#   it for every method.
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
# the paper's clustering: the targets in this order split into consecutive clusters, one per
# drone (tr1, tr3 for drone 1; tr2, tr4 for drone 2), with consecutive windows over [0, 2T/3]
# on a 0.25 s grid and the home window [2T/3, T] (towerbench/scenarios/allocation.py)
allocation: paper
targets:
  - {name: tr1, box: {lo: [6.0, 3.0, 19.5], hi: [8.0, 5.0, 21.5]}}
  - {name: tr3, box: {lo: [1.5, 8.0, 16.0], hi: [3.5, 10.0, 18.0]}}
  - {name: tr2, box: {lo: [6.0, 13.0, 19.5], hi: [8.0, 15.0, 21.5]}}
  - {name: tr4, box: {lo: [10.5, 8.0, 16.0], hi: [12.5, 10.0, 18.0]}}
homes:
  - {name: home1, drone: 1, start: [2.0, 2.0, 1.0], box: {lo: [1.0, 1.0, 0.0], hi: [3.0, 3.0, 2.0]}}
  - {name: home2, drone: 2, start: [12.0, 16.0, 1.0], box: {lo: [11.0, 15.0, 0.0], hi: [13.0, 17.0, 2.0]}}
