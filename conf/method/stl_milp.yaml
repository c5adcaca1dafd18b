# The exact mixed-integer STL planner (Raman et al. 2014; Belta and Sadraddini 2019): big-M
# encoding of the same mission over the same jerk-optimal knot chain as stl, solved by HiGHS
# (highspy). See towerbench/methods/stl_milp.py for the encoding and each knob.
_target_: towerbench.methods.stl_milp.STLMILPPlanner
name: stl_milp
knot_dt: 2.0          # s between knots (a coarser chain than stl's 1 s: fewer continuous variables)
f_grid_s: 1.0         # the start times an F may pick (the inner G holds on every Ts sample)
hull_splits: 1        # Bernstein sub-intervals per segment for |v|, |a| bounds
hull_pos_splits: 1    # sub-intervals per segment on whose position control points the lazy atoms (obstacles, workspace, separation) hold
time_limit_s: 300.0   # HiGHS's time limit, all lazy rounds together; then status timeout with the incumbent
mip_rel_gap: 1.0e-3
big_m: null           # null: per row, the least M that is sound over the workspace box
rho_floor: 20.0
rho_cap: 5.0          # rho <= rho_cap and <= the mission's a-priori bound (its targets' depth), then <= the last optimal round's bound
lazy_margin_m: 0.5    # left-out rows within this of rho enter the next round
lazy_window_s: 5.0    # atoms under a G longer than this are lazy
lazy_rounds: 12
lazy_neighbours: 1    # an (atom, segment) that enters brings its neighbouring segments
reg_weight: 0.0    # L1 of the knot accelerations, so that equally robust plans are calm
rest_at_end: true
threads: 1
heuristic_effort: 0.5  # HiGHS mip_heuristic_effort
mip_seed: true        # the run's seed is HiGHS's random_seed
carry_incumbent: true   # each lazy round starts from the last one's solution, repaired into a complete start
carry_time_s: 20.0    # the time the completion of a carried start may take (then the LP repair)
stl_start: true       # the stl plan (same seed, within time_limit_s) moved onto this chain is a start of every round
polish: true          # stl_start: the completed stl chain improved by a neighbourhood search in the whole model (every lazy row in)
polish_time_s: 60.0   # the time that search may take, within time_limit_s
polish_starts: 3       # at most this many stl plans polished: the run's seed's, then initial routes seeded from it, while short of the bound
