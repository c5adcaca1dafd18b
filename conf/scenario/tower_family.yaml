# A generated tower scenario (towerbench/scenarios/generate.py): n drones, m targets, seeded.
#   towerbench scenario=tower_family scenario.n_drones=8 scenario.n_targets=16 scenario.seed=3
_target_: towerbench.scenarios.generate.tower_family
name: tower_${.n_drones}d${.n_targets}t_s${.seed}
n_drones: 2
n_targets: 4
seed: 0
T: 60.0
allocation: balanced
