# Power-tower inspection, case B of Silano et al. (Fig. 4): 4 drones, 8 targets, T = 60 s.
# The scene of power_tower_2d4t with eight 2 m target boxes, two per side of the tower (upper
# at the camera, lower at the lights), and four homes in the corners. Coordinates are ours.
#
# Allocation (towerbench/scenarios/allocation.py) decides each drone's targets, their order
# and windows; `scenario.allocation=paper` is the paper's clustering (the listed targets
# split in order into 4 clusters of 2: drone 1 gets tr1 and tr2, on opposite sides of the
# tower), `balanced` (default) a balanced assignment by distance with ordered routes.
# The mission is then the stated one (see power_tower_2d4t.yaml), generated as text in the
# mission language from the allocation and exported in scenario.json.
defaults:
  - power_tower_2d4t
  - _self_
name: power_tower_4d8t
description: "4 drones, 8 targets around the tower (paper Fig. 4)"
allocation: balanced
targets:
  - {name: tr1, box: {lo: [6.0, 3.0, 19.5], hi: [8.0, 5.0, 21.5]}}    # -y, upper
  - {name: tr2, box: {lo: [6.0, 13.0, 19.5], hi: [8.0, 15.0, 21.5]}}  # +y, upper
  - {name: tr3, box: {lo: [1.5, 8.0, 19.5], hi: [3.5, 10.0, 21.5]}}   # -x, upper
  - {name: tr4, box: {lo: [10.5, 8.0, 19.5], hi: [12.5, 10.0, 21.5]}} # +x, upper
  - {name: tr5, box: {lo: [6.0, 3.0, 15.5], hi: [8.0, 5.0, 17.5]}}    # -y, lower
  - {name: tr6, box: {lo: [6.0, 13.0, 15.5], hi: [8.0, 15.0, 17.5]}}  # +y, lower
  - {name: tr7, box: {lo: [1.5, 8.0, 15.5], hi: [3.5, 10.0, 17.5]}}   # -x, lower
  - {name: tr8, box: {lo: [10.5, 8.0, 15.5], hi: [12.5, 10.0, 17.5]}} # +x, lower
homes:
  - {name: home1, start: [2.0, 2.0, 1.0], box: {lo: [1.0, 1.0, 0.0], hi: [3.0, 3.0, 2.0]}}
  - {name: home2, start: [12.0, 2.0, 1.0], box: {lo: [11.0, 1.0, 0.0], hi: [13.0, 3.0, 2.0]}}
  - {name: home3, start: [2.0, 16.0, 1.0], box: {lo: [1.0, 15.0, 0.0], hi: [3.0, 17.0, 2.0]}}
  - {name: home4, start: [12.0, 16.0, 1.0], box: {lo: [11.0, 15.0, 0.0], hi: [13.0, 17.0, 2.0]}}
