# rrtstar on a fifth of its default budget, for sweeps of the tests' small scene (mini_flight): every leg there
# still ends in OMPL's exact solution, in 0.6 s against 5 s a run
defaults:
  - rrtstar
  - _self_
motion_checks_per_leg: 300
