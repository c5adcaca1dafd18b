# @package _global_
# The exact mixed-integer planner (method=stl_milp, HiGHS) side by side with stl: on the paper's
# 2d4t, on its short variant (T = 36 s) and on 4d8t, under stl_milp's stated time limit (300 s).
# Seeds are HiGHS's random_seed for stl_milp (branching, so which optimal plan is found and when)
# and stl's initial route. 2d4t and 4d8t under stl are in experiment=paper.
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t_short,power_tower_2d4t
      method: stl_milp,stl
      seed: range(0,2)
