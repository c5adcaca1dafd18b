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
goal_bias: 0.05           # OMPL RRTstar goal bias (its default)
leg_rounds: 2             # a leg without an exact solution gets up to this many budgets
goal_joins: 25            # then the tree's 25 vertices nearest the goal try the direct connection
replans: 3                # rounds of re-planning a conflicting leg around the earlier drones
priority_orders: 3        # re-plan the fleet with the first failing drone first, up to this many orders
max_wait_s: 20.0          # longest hover before a leg, to let an earlier drone pass
wait_step_s: 0.25
