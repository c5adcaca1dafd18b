# A generated tower scenario (towerbench/scenarios/generate.py): n drones, m targets (default
# 2 n), seeded; validated like the paper scenarios.
#   towerbench scenario=tower_family scenario.n_drones=8 scenario.seed=3
_target_: towerbench.scenarios.generate.tower_family
name: tower_family_${.n_drones}d_s${.seed}
n_drones: 2
n_targets: null
seed: 0
T: 60.0
allocation: balanced
