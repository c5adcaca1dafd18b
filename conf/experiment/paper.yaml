# @package _global_
# The paper's table and figures: the paper scenarios x methods x seeds. Results are committed
# in results/ so that `python -m paper_figs.make_all` rebuilds every figure from a fresh clone.
# Run it one job at a time (the default launcher) so that runtimes are not shared.
#   towerbench experiment=paper
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t,power_tower_4d8t
      method: stl,stl_energy,rrtstar
      seed: range(0,10)
