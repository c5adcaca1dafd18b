# Kinodynamic RRT* baseline (Webb and van den Berg, ICRA 2013) on OMPL's RRTstar over
# (position, velocity) with optimal double-integrator steering; drones planned one after
# another with space-time corridors. See towerbench/methods/rrtstar.py.
_target_: towerbench.methods.rrtstar.KinodynamicRRTStar
name: rrtstar
effort_weight: 1.0          # rho: steering cost = time + rho * integral |a|^2
motion_checks_per_leg: 1500 # the budget, in motion checks (deterministic per seed): about 8 s for 2d4t here
goal_threshold: 0.6         # 6-D distance to the goal state (target centre at rest)
clearance_m: 0.3
separation_margin_m: 0.3
hover_extra_s: 0.5          # hover at a target for dwell_s plus this
range: 100.0
check_dt_s: 0.05
max_corridor_rounds: 4
