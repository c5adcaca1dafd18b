# @package _global_
# The paper's table and figures: paper scenarios x methods x seeds. Results are committed in
# results/ so that `python -m paper_figs.make_all` rebuilds every figure from a fresh clone.
#   towerbench experiment=paper hydra/launcher=joblib
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t
      method: stl
      seed: 0,1,2
