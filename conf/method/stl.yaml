# The STL planner of Silano et al. (eq. 3): CasADi + IPOPT maximising smooth robustness
# over jerk-optimal primitives. See towerbench/methods/stl_planner.py for each knob.
_target_: towerbench.methods.stl_planner.STLPlanner
name: stl
knot_dt: 1.0          # s between knots (position, velocity, acceleration per axis)
eval_dt: 0.5          # s between the samples of the smooth stage (the exact stage uses the scenario's Ts)
c: null               # LSE scaling; null takes the scenario's (Table I: 5)
min_encoding: epigraph  # epigraph: exact min (z <= every leaf); lse: Def. 2 for mins too
fan_in: 16
hull_splits: 2        # Bernstein sub-intervals per segment for |v|, |a| bounds
energy_weight: 0.0     # > 0 turns on the energy-aware objective of eq. (4) (method=stl_energy)
reg_weight: 1.0e-4
rest_at_end: true
cruise_mps: 1.5       # initial-guess cruise speed
guess_margin_m: 1.0   # initial-guess clearance from obstacles
guess_jitter_m: 0.5   # seeds other than 0 aim the initial route up to this far from each target's centre (what makes seeds differ)
max_iter: 1000
max_wall_time_s: 300.0   # wall-time budget of the whole plan (every stage and solve); then status timeout
tol: 1.0e-4           # IPOPT tol of the smooth stage (the exact stage refines: exact_tol)
print_level: 0
linear_solver: mumps
mumps_pivot_order: 6  # QAMD ordering (quasi-dense rows): measured fastest here on 2d4t and 4d8t
fallback: true        # retry once from a slower initial route if IPOPT fails (not on limits)
# beyond the paper (towerbench/methods/stl_planner.py, Problem): rows that cannot be active are left
# out until the exact check finds them violated; then an exact stage on the Ts grid
lazy: true            # working sets of rows, checked exactly after every solve
lazy_margin_m: 1.0    # a lazy row is kept when within this of its block's value
hull_frac: 0.5        # a hull row is kept beyond this fraction of its bound
lazy_min_leaves: 64   # epigraph blocks with this many leaves have lazy rows
lazy_rounds: 5        # solves per stage at most; the last but one adds every row left out
last_margin_m: 1.0    # but only the rows within this of their block's value (m; null: every row)
last_hull_frac: null  # and only the hull rows beyond this fraction of their bound (null: every hull row)
polish: true          # exact stage: each F / or fixed to its witness, each keep-out to its face, on the Ts grid
skip_at_ceiling: true   # no exact stage after a smooth plan that meets every row at the mission's ceiling (no plan is more robust)
trust_m: 0.5          # the exact stage moves position knots at most this far per solve
trust_moves: 4        # the exact stage re-centres its trust region at most this often (rounds of their own)
trust_gain_m: 0.005   # and again only when the robustness rose this much (m) since the last re-centring
exact_margin_m: 0.4   # the exact stage's lazy margin
mu_strategy: adaptive  # IPOPT's barrier update (adaptive or monotone)
mu_max: 1.0e-3        # the adaptive update's ceiling on the barrier parameter (null: IPOPT's, 1e5); it ends the tail over seeds
warm_duals: true      # a re-solve after rows were added starts from the last multipliers
warm_mu_init: 1.0e-4
warm_meets_rows: true   # and (smooth stage) with block values lowered to what its positions give over every row: a start meeting every mission row
exact_tol: 1.0e-6       # IPOPT tol of the exact stage
restarts: 2           # new starts (drawn from seed and attempt) when a plan ends under restart_below x the mission's ceiling
restart_below: 0.95   # the ceiling: what no plan from these starts can exceed (towerbench/stl/bounds.py)
restart_early_below: 0.9  # a smooth round under this x the ceiling ends the attempt before its exact stage
anytime: true         # anytime data: each IPOPT iteration's robustness variable and row violation (progress.csv)
