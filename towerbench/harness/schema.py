"""The schema of a result row: one module owns every column, its type and its meaning.

``results/README.md`` is generated from here (``python -m towerbench.harness.schema``) and a test
checks that the committed file matches. Missing values are NaN (empty in CSV, null in JSON).
"""

from __future__ import annotations

import functools
import re
import sys

# (name or pattern, type, description). Patterns use <...> for the variable part.
COLUMNS: list[tuple[str, str, str]] = [
    # keys
    ("scenario", "str", "scenario name (conf/scenario/<name>.yaml)"),
    ("method", "str", "method name (conf/method/<name>.yaml)"),
    ("seed", "int", "seed passed to plan()"),
    ("config_hash", "str", "hash of the resolved scenario, method and seed; equal hashes are the same run"),
    ("overrides", "str", "the command-line overrides beyond scenario, method and seed, as Hydra states them "
                         "(empty for none): the run's variant"),
    ("run_dir", "str", "run directory, relative to the folder holding runs.csv (added by collect)"),
    ("trajectory_sha256", "str", "SHA-256 of the run's trajectory.csv (added by collect): rows with equal values "
                                 "planned the same trajectory and are one sample, not replicates"),
    # suites (towerbench.suite; only in rows of a suite's instances)
    ("suite", "str", "the suite the instance belongs to (its manifest.json's suite)"),
    ("instance", "str", "the instance's name in its suite (also its scenario name)"),
    ("instance_seed", "int", "the seed the instance's geometry was drawn with (not the run's seed)"),
    ("var_<key>", "any", "the instance's variation <key> (n_drones, targets_per_drone, towers, obstacles, tightness "
                         "= T / T_est, homes, T, spacing_m)"),
    # parameters
    ("p_scenario_<key>", "float", "scenario parameter <key>: Ts, T (s), v_max (m/s), a_max (m/s^2), delta_min (m), "
                                  "c, dwell_s (s), n_drones, n_targets, n_obstacles"),
    ("p_method_<key>", "any", "method option <key>, as configured"),
    ("p_harness_timeout_s", "float", "the limit on plan, flight and checks the run was made with (s): "
     "harness.timeout_s, or less inside a Slurm job whose time limit left less (a timeout row's message says so)"),
    # outcome
    ("status", "str", "the run's status: solved, acceptable, approximate (OMPL), iteration_limit, timeout, infeasible, invalid_output, "
                      "error, crashed"),
    ("solver_status", "str", "the solver's own words, as returned (IPOPT return_status)"),
    ("message", "str", "what went wrong, when something did"),
    ("success", "bool", "status solved/acceptable and every check below passed (stl_satisfied, collision_free, "
                        "in_workspace, separated, within_bounds, consistent)"),
    ("stl_satisfied", "bool", "exact mission robustness > 0"),
    ("collision_free", "bool", "FCL signed distance to every obstacle > 0 at every sample"),
    ("in_workspace", "bool", "every sample inside the workspace"),
    ("separated", "bool", "every pair of drones at least delta_min apart at every sample"),
    ("within_bounds", "bool", "|v| <= v_max and |a| <= a_max per axis at every sample, both as exported and as the "
                              "positions' finite differences imply (max_fd_v_mps, max_fd_a_mps2)"),
    ("consistent", "bool", "positions, velocities and accelerations describe one motion: on every Ts step the "
                           "trapezoid rule explains dp within Ts^2 a_max / 4 and dv within Ts a_max, per axis"),
    # metrics
    ("robustness", "float", "exact STL robustness of the mission at t = 0 (m), from the trajectory"),
    ("robustness_<name>", "float", "exact robustness of the named sub-formula <name> (m)"),
    ("min_separation_m", "float", "smallest distance between two drones (m)"),
    ("clearance_<obstacle>_m", "float", "smallest FCL signed distance to <obstacle> (m, negative inside)"),
    ("min_clearance_m", "float", "smallest FCL signed distance to any obstacle (m)"),
    ("min_workspace_margin_m", "float", "smallest distance inside the workspace faces (m, negative outside)"),
    ("max_abs_v<axis>_mps", "float", "largest |v| along <axis> in x, y, z (m/s)"),
    ("max_abs_a<axis>_mps2", "float", "largest |a| along <axis> in x, y, z (m/s^2)"),
    ("max_fd_v_mps", "float", "largest |p[k+1] - p[k]| / Ts on any axis: the velocity the positions imply (m/s)"),
    ("max_fd_a_mps2", "float", "largest |p[k+1] - 2 p[k] + p[k-1]| / Ts^2 on any axis: the acceleration the "
                               "positions imply (m/s^2)"),
    ("consistency_p_m", "float", "largest |p[k+1] - p[k] - Ts (v[k] + v[k+1]) / 2| on any axis (m)"),
    ("consistency_v_mps", "float", "largest |v[k+1] - v[k] - Ts (a[k] + a[k+1]) / 2| on any axis (m/s)"),
    ("energy_proxy_m2ps3", "float", "sum over drones of the integral of ||a||^2 dt (m^2/s^3)"),
    ("energy_J", "float", "rotor energy of all drones (J): momentum-theory model of a DJI F450-class quadrotor "
                          "(towerbench/metrics/energy.py)"),
    ("energy_J_d<k>", "float", "rotor energy of drone <k> (J)"),
    ("peak_power_W", "float", "largest rotor power of any drone at any sample (W)"),
    ("path_length_m", "float", "sum over drones of the path length (m)"),
    ("mission_time_s", "float", "time by which every drone has visited its targets and is home (s)"),
    ("end_speed_mps", "float", "largest speed of any drone at T: the mission ends at rest (m/s)"),
    # effort
    ("iterations", "int", "solver iterations"),
    ("runtime_s", "float", "wall time of plan(), measured by the harness (s)"),
    ("build_time_s", "float", "time the method spent building its problem (s)"),
    ("solve_time_s", "float", "time the method spent in its solver (s)"),
    ("mip_gap", "float", "the method's own relative optimality gap, PlanResult.gap (stl_milp: of the returned "
                         "plan's rho to the last round's dual bound; NaN for a method that reports none)"),
    ("solver_robustness", "float", "the robustness the method's own model claims, PlanResult.claimed_robustness "
                                   "(stl_milp: the MILP's rho, a lower bound of the exact robustness; NaN for a method "
                                   "that claims none); `robustness` is what counts"),
    # flight (towerbench/sim; only in rows of flown runs, flight=... other than none)
    ("flight", "str", "flight config name (conf/flight/<name>.yaml)"),
    ("p_flight_<key>", "any", "flight option <key> (rate_hz, replanner_<option>; disturbances as JSON)"),
    ("flight_status", "str", "flown, not_flown (the run has no trajectory to fly) or error"),
    ("flight_message", "str", "why the flight failed, when it did"),
    ("track_rms_m", "float", "RMS over drones and Ts samples of |p_flown - p_planned| (m)"),
    ("track_rms_m_d<k>", "float", "RMS tracking error of drone <k> (m)"),
    ("track_max_m", "float", "largest |p_flown - p_planned| (m)"),
    ("track_ref_rms_m", "float", "RMS of |p_flown - p_reference|, the reference including replanned segments (m)"),
    ("flown_success", "bool", "the flown path satisfies the mission (exact robustness > 0), is collision free, "
                              "in the workspace and separated"),
    ("flown_rotor_energy_J", "float", "shaft energy of the simulated rotors, integral of sum k_m omega^3 (J)"),
    ("flown_max_tilt_deg", "float", "largest tilt of a drone's thrust axis from vertical (deg)"),
    ("flown_max_rotor_speed_frac", "float", "largest commanded rotor speed over the rotor limit (> 1: saturated)"),
    ("flown_<metric>", "any", "the plan check or metric <metric> above, computed on the flown path"),
    ("n_triggers", "int", "event-triggered replanner: triggers (|p_flown - p_reference| > eta at a check)"),
    ("n_replanned", "int", "triggers that gave the drone a checked replanned segment"),
    ("n_rejoined", "int", "replanned segments that ran to their rejoin time (not superseded by a later trigger) and "
                          "ended within eta of the plan"),
    ("n_held", "int", "checks past eta at which the trigger was held because an external force still acted "
                      "(replanner.hold_force_N)"),
    ("replan_latency_max_ms", "float", "largest wall time from a trigger to its replanned segment (ms)"),
    ("replan_latency_median_ms", "float", "median wall time from a trigger to its replanned segment (ms)"),
    ("replan_prepare_s", "float", "time to build the replanner's NLPs before the flight (s)"),
    ("flight_wall_s", "float", "wall time of the flight simulation (s)"),
    # provenance
    ("git_sha", "str", "commit of the code that ran; unknown when it ran from an install, not a git checkout "
                       "(then v_towerbench says which)"),
    ("git_dirty", "bool", "tracked files had uncommitted changes (empty outside a git checkout)"),
    ("host", "str", "machine name"),
    ("cpu", "str", "CPU model"),
    ("n_cpus", "int", "CPUs seen by the process"),
    ("python", "str", "Python version"),
    ("timestamp_utc", "str", "when the row was written"),
    ("v_<package>", "str", "version of <package> (towerbench itself, numpy, scipy, casadi, python_fcl, hydra_core, "
                           "pandas, matplotlib, ompl, rotorpy)"),
]

_PATTERNS = [(re.compile("^" + re.escape(n).replace(re.escape("<"), "<").replace(re.escape(">"), ">")
                         .replace("<key>", ".+").replace("<name>", ".+").replace("<obstacle>", ".+")
                         .replace("<axis>", "[xyz]").replace("<metric>", ".+").replace("<k>", "[0-9]+").replace("<package>", ".+") + "$"), n)
             for n, _, _ in COLUMNS]


@functools.lru_cache(maxsize=4096)  # a pure function of the name: every row read asks it of each of its columns
def spec_of(column: str) -> str | None:
    """The schema entry (name or pattern) a column belongs to, or None if it is unknown."""
    for rx, name in _PATTERNS:
        if rx.match(column):
            return name
    return None


def _type_ok(kind: str, v) -> bool:
    if v is None or kind == "any":
        return True
    if kind == "bool":
        return isinstance(v, bool)
    if kind == "str":
        return isinstance(v, str)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return False
    return kind == "float" or float(v).is_integer()


def type_errors(row: dict) -> list[str]:
    """Values whose JSON type is not their column's (a string "False" where a bool belongs)."""
    kinds = {name: kind for name, kind, _ in COLUMNS}
    out = []
    for col, v in row.items():
        spec = spec_of(col)
        if spec is not None and not _type_ok(kinds[spec], v):
            out.append(f"column {col!r} must be {kinds[spec]} (got {v!r})")
    return out


def order(columns) -> list[str]:
    """Columns sorted by their schema entry, then by name."""
    rank = {name: i for i, (name, _, _) in enumerate(COLUMNS)}
    return sorted(columns, key=lambda c: (rank.get(spec_of(c), len(rank)), c))


def readme_text() -> str:
    lines = [
        "# Result tables",
        "",
        "`runs.csv` holds one row per run, gathered by `python -m towerbench.collect` from the run",
        "directories (`result.json`). `summary.md` and `summary.tex` aggregate it per scenario and",
        "method. This file is generated from `towerbench/harness/schema.py` (`python -m towerbench.harness.schema`).",
        "Missing values are empty (NaN), never 0.",
        "",
        "| column | type | meaning |",
        "|---|---|---|",
    ]
    lines += [f"| `{n}` | {t} | {d} |" for n, t, d in COLUMNS]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.stdout.write(readme_text())
