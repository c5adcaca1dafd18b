"""The STL planner of Silano et al. (eq. 3): maximise smooth robustness over jerk-optimal primitives.

Decision variables are knot states (position, velocity, acceleration per axis) every
``knot_dt`` seconds; between knots each axis follows the fixed-end jerk-optimal primitive, so
every sampled position is a linear function of two neighbouring knots
(``towerbench.dynamics.knots``). The mission is encoded by ``towerbench.stl.encoding``: one
variable z per min/max block, kept below the block's value by exact epigraph rows (mins) or
log-sum-exp rows (maxima, Def. 2). The problem is solved in two stages (``Problem``): the
paper's smooth stage on the ``eval_dt`` grid, then an exact stage on the Ts grid with every max
fixed to its witness. Rows that cannot be active wait outside the solve until an exact check of
the solution finds them violated. |v| <= v_max and |a| <= a_max hold on the whole trajectory,
not only at knots: they are imposed on the Bernstein coefficients of each segment's velocity
(degree 4) and acceleration (degree 3) polynomials (convex-hull property), on ``hull_splits``
sub-intervals per segment. The problem couples all axes and drones (polytope and separation
predicates), so it is solved jointly, not per axis as eq. (3) suggests.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from typing import Literal

import casadi as ca
import numpy as np
import scipy.sparse

from towerbench.dynamics.knots import hull_weights, jerk_weights, per_segment, sample_chain, sample_map, to_dm
from towerbench.contract import PlanResult, Status, Trajectory, anytime_active, report_anytime, report_progress
from towerbench.methods.initial_guess import knot_guess
from towerbench.optim import ipopt
from towerbench.options import check_instance, option
from towerbench.optim.lazy import solve_lazily
from towerbench.optim.nlp import NLPBuilder, listening
from towerbench.scenarios import Scenario
from towerbench.stl.encoding import Affine, Blocks, MissionEncoding
from towerbench.stl.formula import MAX, Signal


@dataclass
class STLPlanner:
    """CasADi + IPOPT planner maximising the mission's smooth robustness (eq. 3)."""

    name: str = "stl"
    knot_dt: float = option(1.0, gt=0)
    eval_dt: float = option(0.5, gt=0)  # the smooth stage's grid; the exact stage uses the scenario's Ts
    c: float | None = option(None, gt=0)  # LSE scaling; None takes the scenario's (Table I: 5)
    hull_splits: int = option(2, ge=1)
    min_encoding: Literal["epigraph", "lse"] = "epigraph"  # "epigraph" (exact min) or "lse" (Def. 2 for mins too)
    fan_in: int = option(16, ge=2)  # LSE blocks with more leaves become a tree of blocks (same value)
    energy_weight: float = option(0.0, ge=0)  # eq. (4): weight of eps' eps with eps >= a^2 on the eval grid; 0 is eq. (3)
    reg_weight: float = option(1e-4, ge=0)  # weight of the integral of jerk^2: among equally robust plans, the smoothest
    rest_at_end: bool = True
    cruise_mps: float = option(1.5, gt=0)
    guess_margin_m: float = option(1.0, ge=0)
    guess_jitter_m: float = option(0.5, ge=0)  # seeds other than 0 aim the initial route up to this far from each target's centre
    max_iter: int = option(1000, ge=1)
    max_wall_time_s: float = option(300.0, gt=0)
    tol: float = option(1e-4, gt=0)  # the smooth stage's; the exact stage has exact_tol
    print_level: int = option(0, ge=0, le=12)
    linear_solver: str = "mumps"
    fallback: bool = True  # retry once from a slower initial route when IPOPT returns no plan
    mumps_pivot_order: int = option(6, ge=0, le=7)  # QAMD: handles the quasi-dense rows; 4d8t solve 29 s against 45 s with AMD
    lazy: bool = True  # rows that cannot be active stay out of the solve until the exact check finds them violated
    lazy_margin_m: float = option(1.0, gt=0)  # a lazy row is in the working set when within this of its block's value
    hull_frac: float = option(0.5, gt=0)  # a hull row is in the working set beyond this fraction of its bound
    lazy_min_leaves: int = option(64, ge=2)  # epigraph blocks with this many leaves have lazy rows
    lazy_rounds: int = option(5, ge=1)  # solves at most; the last but one adds every row left out
    # ... or, if set, only those within this of their block's value (at 32 drones "every row" is 240 k more rows,
    # and the round that adds them costs more than the others together); null: every row
    last_margin_m: float | None = option(1.0, gt=0)
    # and of the hull rows left out, only those beyond this fraction of their bound (null: every one). Hull rows are
    # the most numerous: on 4d8t that round added 10.6 k of 13 k hull rows none of which was near its bound
    last_hull_frac: float | None = option(None, ge=0)
    polish: bool = True  # then fix each F/or to its best witness time and maximise the exact robustness
    # skip that exact stage when the smooth stage's plan meets every row and its exact robustness is already the
    # mission's ceiling (towerbench.stl.bounds: what no plan from these starts can exceed): no exact stage could raise
    # it. With energy_weight > 0 the exact stage always runs (it may trade robustness for energy)
    skip_at_ceiling: bool = True
    trust_m: float = option(0.5, gt=0)  # the exact stage moves position knots at most this far per solve
    trust_moves: int = option(4, ge=0)  # the exact stage re-centres its trust region at most this often (its own rounds)
    trust_gain_m: float = option(0.005, ge=0)  # and again only when the robustness rose this much since the last time
    exact_margin_m: float = option(0.4, gt=0)  # the exact stage's lazy margin (it starts near its optimum, in a trust region)
    mu_strategy: Literal["adaptive", "monotone"] = "adaptive"  # IPOPT's barrier update
    # the adaptive update's ceiling on the barrier parameter (IPOPT's own: 1e5). From some starts the update raised
    # it to 0.1 a few iterations in, the iterate went to the barrier's centre, far from the optimum (objective
    # -0.5 -> +8), and crawled back over 200-400 iterations; that was the tail over seeds. null: IPOPT's cap
    mu_max: float | None = option(1e-3, gt=0)
    warm_duals: bool = True  # a re-solve after rows were added starts from the last multipliers
    warm_mu_init: float = option(1e-4, gt=0)  # and from a small barrier parameter
    # and (smooth stage) with each block's value at most what the last solution's positions give over every row,
    # so that its start meets every mission row, the added ones included (Problem.meeting_every_row)
    # (on since mu_max: 4d8t seed 512's second round started 19 m inside the rows it had just added and spent 260
    # iterations in IPOPT's restoration phase; 4d8t seeds 500-519 4.34x -> 3.11x the median)
    warm_meets_rows: bool = True
    exact_tol: float = option(1e-6, gt=0)  # IPOPT's tol in the exact stage: at 1e-5 it stops about 0.005 m short on 2d4t
    anytime: bool = True  # report every IPOPT iteration's robustness variable and row violation (report_anytime)
    restarts: int = option(2, ge=0)  # new starts when a solve ends far below the mission's ceiling
    restart_below: float = option(0.95, gt=0, le=1)  # "far below": under this fraction of the ceiling
    # an attempt is ended early, before its exact stage, when a smooth round falls under this fraction of the
    # ceiling. Lower than restart_below: the smooth value is under the exact one, and the exact stage lifts it
    # (4d8t seed 3017: a round at +0.945, finished +0.984; seed 506: +0.959, finished +0.993)
    restart_early_below: float = option(0.9, gt=0, le=1)

    def __post_init__(self):
        check_instance(self, "method")
        if self.restart_early_below > self.restart_below:
            raise ValueError(f"method.restart_early_below must be at most method.restart_below = "
                             f"{self.restart_below} (got {self.restart_early_below})")

    def validate(self, scenario: Scenario) -> None:
        """Raise ValueError if this configuration cannot plan ``scenario`` (grids, intervals)."""
        self._grid(scenario)
        try:
            scenario.mission.check(self.eval_dt, scenario.params.T)
        except ValueError as e:  # say which grid, and one that fits
            fits = next((dt for dt in (0.25, 0.2, 0.1, 0.05, 0.025) if dt >= scenario.params.Ts - 1e-12
                         and self._fits(scenario, dt)), None)
            hint = (f"; method.eval_dt={fits:g} fits this mission" if fits is not None else
                    "; give the mission's times on that grid")
            raise ValueError(f"scenario.mission: {str(e).replace('Ts = ', 'method.eval_dt = ')} (stl evaluates the "
                             f"mission on method.eval_dt = {self.eval_dt:g} s in its smooth stage){hint}") from None
        why = ipopt.rejects(self.linear_solver)
        if why is not None:
            raise ValueError(f"method.linear_solver = {self.linear_solver!r} cannot be used by this IPOPT ({why}); "
                             f"mumps always can")

    def plan(self, scenario: Scenario, *, seed: int = 0) -> PlanResult:
        """Solve; if IPOPT fails (infeasible, error), try once more from a slower, wider route.

        Iteration and time limits are the user's budget and are not retried. The seed chooses
        the initial guess: 0 the plain timed route, any other a seeded variant of it (targets
        aimed up to ``guess_jitter_m`` from their centres, cruise speed scaled by 0.8-1.2), so
        seeds are replicates of where the optimizer starts; the solve itself is deterministic.
        """
        first = self._restarting(scenario, self, seed)
        if not self.fallback or first.status not in (Status.INFEASIBLE, Status.ERROR, Status.INVALID_OUTPUT):
            return first
        slower = dataclasses.replace(self, cruise_mps=0.6 * self.cruise_mps, guess_margin_m=1.5 * self.guess_margin_m,
                                     fallback=False)
        second = self._restarting(scenario, slower, seed)
        info = dict(second.info, attempts=2, first_solver_status=first.solver_status)
        return dataclasses.replace(
            second, info=info,
            build_time_s=(first.build_time_s or 0.0) + (second.build_time_s or 0.0),
            solve_time_s=(first.solve_time_s or 0.0) + (second.solve_time_s or 0.0),
            message=f"first attempt: {first.solver_status}; retried from a slower initial route")

    @staticmethod
    def _restarting(scenario: Scenario, cfg: "STLPlanner", seed: int) -> PlanResult:
        """Solve from the seed's start; while the robustness stays under ``restart_below`` of the mission's
        ceiling (``towerbench.stl.bounds``: no trajectory can exceed it), solve again from a new start drawn
        from (seed, attempt), at most ``restarts`` times, and keep the most robust plan.

        An attempt ends early as soon as a round of its smooth stage is under the lower bar
        ``restart_early_below`` of the ceiling (the rows a round leaves out would only lower the smooth
        optimum, but the exact stage then lifts it: the smooth value is under the exact one); a finished
        attempt under ``restart_below`` is planned again as well. The last attempt always runs
        to the end, and a finished plan is preferred to one ended early. Times and iterations add up over
        the attempts (each one's are in info ``restarts``), and the plan budget ``max_wall_time_s`` is
        theirs together. The ceiling knows the starts, so a cap they set (drones that start 3.2 m apart
        keep at most 0.2 m of a 3 m separation) is not taken for a poor optimum.
        """
        from towerbench.stl.bounds import robustness_range

        ceiling = robustness_range(scenario.mission, scenario.starts)[1]
        bar = cfg.restart_below * ceiling if 0 < ceiling < np.inf and cfg.restarts else None
        early_bar = None if bar is None else cfg.restart_early_below * ceiling
        t0, kept, tried = time.perf_counter(), None, []
        iters = solve_s = build_s = 0.0
        for k in range(cfg.restarts + 1 if bar is not None else 1):
            last = bar is None or k == cfg.restarts
            res = STLPlanner._solve(scenario, cfg, seed, attempt=k, bar=None if last else early_bar, t0=t0,
                                    ceiling=ceiling)
            iters, solve_s, build_s = iters + (res.iterations or 0), solve_s + (res.solve_time_s or 0.0), \
                build_s + (res.build_time_s or 0.0)
            early = "poor_at" in res.info
            r = res.info["poor_at"] if early else None
            if not early and res.status.has_plan and res.trajectory is not None:
                r = float(scenario.mission.robustness(Signal(res.trajectory.p, scenario.params.Ts)))
            tried.append({"attempt": k, "status": res.solver_status, "ended_early": early,
                          "robustness": None if r is None else round(r, 6), "iterations": res.iterations,
                          "plan_s": round((res.build_time_s or 0.0) + (res.solve_time_s or 0.0), 4)})
            # a finished plan beats one ended early; among finished plans, one with a plan, then the most robust
            score = (not early, res.status.has_plan, -np.inf if r is None else r)
            if kept is None or score > kept[1]:
                kept = (res, score)
            if last or (not early and r is not None and r >= bar) or res.status in (Status.TIMEOUT,
                                                                                 Status.ITERATION_LIMIT):
                break  # good enough, or the user's budget is spent: limits are not retried
        res = kept[0]
        if len(tried) == 1:
            return res
        info = dict(res.info, restarts=tried, restart_bar=round(bar, 6), restart_early_bar=round(early_bar, 6))
        info.pop("poor_at", None)
        return dataclasses.replace(res, info=info, iterations=int(iters), solve_time_s=solve_s, build_time_s=build_s)

    @staticmethod
    def _solve(scenario: Scenario, cfg: "STLPlanner", seed: int = 0, attempt: int = 0,
               bar: float | None = None, t0: float | None = None, ceiling: float = np.inf) -> PlanResult:
        """The smooth stage, then (``polish``) the exact stage from its plan: each a lazy-rounds solve.
        With ``bar``, a smooth stage with a round under it stops there (info ``poor_at``). The plan budget
        counts from ``t0`` (the first attempt's start; default now). A smooth plan that meets every row with
        the exact robustness ``ceiling`` (what no plan can exceed) is kept as it is, when ``skip_at_ceiling``
        (info ``exact_stage``)."""
        solves = _Solves(cfg, bar, t0)
        prob = solves.build(lambda: Problem(scenario, cfg, seed=seed, attempt=attempt))
        sol, raw, _ = solves.stage(prob, None, "not solved")
        if solves.poor_at is not None:
            res = solves.result(scenario, prob, sol, raw)
            return dataclasses.replace(res, info=dict(res.info, poor_at=solves.poor_at))
        # a smooth stage that ended with rows still violated is no start, unless its last adding round was told
        # to stop short of every row (last_margin_m, last_hull_frac): its plan is then a start like any, the
        # exact stage checks every row of its own
        if cfg.polish and ipopt.converged(raw) and (not solves.rounds[-1].get("added", 0)
                                                   or cfg.last_margin_m is not None
                                                   or cfg.last_hull_frac is not None):
            smooth, x = prob, np.asarray(sol["x"]).ravel()
            if cfg.skip_at_ceiling and cfg.energy_weight == 0 and not solves.rounds[-1].get("added", 0) \
                    and np.isfinite(ceiling) and np.all(np.isfinite(x)):
                traj = cfg.trajectory(scenario, prob.knot_t, prob.knots(x))
                r = float(scenario.mission.robustness(Signal(traj.p, scenario.params.Ts)))
                if r >= ceiling - 1e-9 * max(1.0, abs(ceiling)):
                    res = solves.result(scenario, prob, sol, raw)
                    return dataclasses.replace(res, info=dict(
                        res.info, exact_stage=f"skipped: the smooth plan's exact robustness {r:+.6f} is the "
                                              f"mission's ceiling {ceiling:+.6f}"))
            # the smooth robustness reached predicts the exact one: rows near it enter the working set
            prob = solves.build(lambda: Problem(scenario, cfg, "exact", start=smooth.knots(x).reshape(-1),
                                                r_hint=max(0.0, -float(sol["f"]))))
            sol, raw, reverted = solves.stage(prob, sol, raw)
            if reverted:  # the exact stage failed: the smooth stage's problem stands
                prob = smooth
        return solves.result(scenario, prob, sol, raw)

    # ---------------------------------------------------------------------------------------
    def _ipopt_options(self) -> dict:
        return ipopt.options(max_iter=self.max_iter, tol=self.tol, mu_strategy=self.mu_strategy,
                             max_wall_time=self.max_wall_time_s, print_level=self.print_level,
                             linear_solver=self.linear_solver, mumps_pivot_order=self.mumps_pivot_order,
                             mu_max=self.mu_max)

    def _fits(self, scn: Scenario, eval_dt: float) -> bool:
        """Whether ``eval_dt`` would pass ``_grid`` with this knot_dt and puts every time of the mission on its grid."""
        if self._grid_problem(scn.params.T, eval_dt) is not None:
            return False
        try:
            scn.mission.check(eval_dt, scn.params.T)
        except ValueError:
            return False
        return True

    def _grid_problem(self, T: float, eval_dt: float) -> str | None:
        """Why knot_dt and ``eval_dt`` cannot grid the horizon ``T``, or None."""
        for key, dt in (("knot_dt", self.knot_dt), ("eval_dt", eval_dt)):
            n = T / dt
            if not (dt > 0 and abs(n - round(n)) < 1e-6):
                return f"method.{key} must divide the horizon T = {T} (got {dt})"
        r = self.knot_dt / eval_dt
        if abs(r - round(r)) > 1e-6:
            return f"method.knot_dt must be a multiple of eval_dt (got {self.knot_dt}, {eval_dt})"
        return None

    def _grid(self, scn: Scenario):
        p = scn.params
        why = self._grid_problem(p.T, self.eval_dt)
        if why is not None:
            raise ValueError(why)
        K = int(round(p.T / self.knot_dt)) + 1
        M = int(round(p.T / self.eval_dt)) + 1
        return np.linspace(0.0, p.T, K), np.linspace(0.0, p.T, M)

    @staticmethod
    def trajectory(scn: Scenario, knot_t: np.ndarray, knots: np.ndarray) -> Trajectory:
        """Sample the knot chain (n_drones, 3, 3, K) on the scenario's Ts grid."""
        t = np.linspace(0.0, scn.params.T, scn.params.n_steps)
        return Trajectory(t, *sample_chain(knot_t, knots, t))


class _Solves:
    """The IPOPT solves of one plan: build and solve time, iterations, cached solvers, one record per round."""

    WALL = "Maximum_WallTime_Exceeded"

    def __init__(self, cfg: "STLPlanner", bar: float | None = None, t0: float | None = None):
        self.cfg, self.t0, self.bar = cfg, time.perf_counter() if t0 is None else t0, bar
        self.build_s, self.solve_s, self.iters, self.hits, self.rounds = 0.0, 0.0, 0, 0, []
        self.nlp = None  # the last problem assembled
        self.poor_at = None  # the robustness of the smooth round that ended the attempt under ``bar``

    def build(self, make):
        t1 = time.perf_counter()
        report_progress(f"building a problem ({len(self.rounds)} IPOPT solves so far)")
        out = make()
        self.build_s += time.perf_counter() - t1
        return out

    def stage(self, prob: "Problem", sol, raw: str):
        """Lazy rounds on ``prob``: (solution, IPOPT status, reverted). ``sol`` and ``raw`` are the previous
        stage's, kept when this stage's first solve is discarded (an exact stage that fails)."""
        cfg, warm = self.cfg, {"w0": prob.w0, "duals": None}
        # rounds that add rows and rounds that only re-centre the trust region are counted apart: the
        # last-but-one adding round adds every row left out, which re-centring must not bring forward
        count = {"adds": 0, "moves": 0, "at_move": -np.inf}
        root = prob.n_x + prob.n_q + prob.enc.root

        def solve(rnd: int):
            cand, cand_raw, w, keys = self._round(prob, warm["w0"], warm["duals"])
            ok = ipopt.converged(cand_raw) and bool(np.all(np.isfinite(w)))
            if prob.exact and not ok and cand_raw != self.WALL:
                return None
            return cand, cand_raw, w, keys, ok

        def grow(step, rnd: int) -> bool:
            cand, _, w, keys, _ = step
            self.rounds[-1]["robustness"] = round(float(w[root]), 6)
            if self.bar is not None and not prob.exact and w[root] < self.bar:
                self.poor_at = float(w[root])  # a relaxation's optimum: the rows left out would only lower it
                return False
            added = prob.add_violated(w, last=count["adds"] == cfg.lazy_rounds - 2)
            count["adds"] += added > 0
            self.rounds[-1]["added"] = added
            # re-centred while it pays: by trust_gain_m of robustness since the last re-centring
            moved = (prob.exact and count["moves"] < cfg.trust_moves and w[root] >= count["at_move"] + cfg.trust_gain_m
                     and prob.at_trust_bound(w))
            if moved:
                count["moves"], count["at_move"] = count["moves"] + 1, float(w[root])
            self.rounds[-1]["trust_recentred"] = bool(moved)
            if added == 0 and not moved:
                return False
            warm["w0"] = prob.meeting_every_row(w) if cfg.warm_meets_rows and not prob.exact else w
            warm["duals"] = (np.asarray(cand["lam_x"]).ravel(), dict(zip(keys, np.asarray(cand["lam_g"]).ravel())))
            return True

        out = solve_lazily(cfg.lazy_rounds + (cfg.trust_moves if prob.exact else 0), solve, lambda step: step[4], grow)
        if out.solution is not None:
            sol, raw = out.solution[0], out.solution[1]
        return sol, raw, out.discarded

    def _round(self, prob: "Problem", w0: np.ndarray, duals):
        """One solve of ``prob``'s working set from w0 (warm from ``duals`` when given)."""
        cfg = self.cfg
        t1 = time.perf_counter()
        nlp = self.nlp = prob.assemble()
        opts = cfg._ipopt_options()
        if prob.exact:
            opts["ipopt.tol"] = cfg.exact_tol
        keys = nlp.row_keys()
        args = {}
        if duals is not None and cfg.warm_duals:
            # a re-solve with more rows: start from the last solution's multipliers
            opts.update(ipopt.warm_start(cfg.warm_mu_init))
            args = {"lam_x0": duals[0], "lam_g0": np.array([duals[1].get(k, 0.0) for k in keys])}
        anytime = cfg.anytime and anytime_active()
        solver, hit = nlp.solver(opts, iterations=anytime)
        self.hits += int(hit)
        bnd = nlp.bounds()
        self.build_s += time.perf_counter() - t1
        rnd = sum(r["stage"] == prob.stage for r in self.rounds) + 1
        report_progress(f"{prob.stage} stage, round {rnd}: IPOPT on {bnd['lbg'].size} rows, {w0.size} variables "
                        f"({self.iters} iterations so far)")
        t2 = time.perf_counter()
        with listening(_iterate_reporter(nlp, prob, bnd, f"{prob.stage} round {rnd}") if anytime else None):
            cand = solver(x0=w0, lbx=bnd["lbx"], ubx=bnd["ubx"], lbg=bnd["lbg"], ubg=bnd["ubg"], **args)
        self.solve_s += time.perf_counter() - t2
        stats = solver.stats()
        cand_raw = str(stats.get("return_status", "unknown"))
        self.iters += int(stats.get("iter_count", 0))
        w = np.asarray(cand["x"]).ravel()
        self.rounds.append({"stage": prob.stage, "build_s": round(t2 - t1, 4),
                            "solve_s": round(time.perf_counter() - t2, 4), "rows": int(bnd["lbg"].size),
                            "variables": int(w.size), "iterations": int(stats.get("iter_count", 0)),
                            "status": cand_raw, "cached_solver": bool(hit)})
        if time.perf_counter() - self.t0 > cfg.max_wall_time_s and cand_raw != self.WALL:
            # max_wall_time_s is the budget of the whole plan, every stage and round together
            cand_raw = self.WALL
            self.rounds[-1]["status"] = f"{self.rounds[-1]['status']}; plan budget of {cfg.max_wall_time_s:g} s spent"
        return cand, cand_raw, w, keys

    def result(self, scenario: Scenario, prob: "Problem", sol, raw: str) -> PlanResult:
        cfg, nlp, rounds = self.cfg, self.nlp, self.rounds
        iters, solve_s, build_s = self.iters, self.solve_s, self.build_s
        status = ipopt.STATUS.get(raw, Status.ERROR)
        x = np.asarray(sol["x"]).ravel()
        info = {"n_variables": int(x.size), "n_constraints": rounds[-1]["rows"], "n_aux": len(prob.enc.blocks),
                "n_candidate_rows": prob.n_candidates(), "rounds": rounds, "cached_solvers": self.hits,
                "c": prob.c, "objective_smooth": -float(sol["f"]), "attempts": 1,
                "costs": [n for n, _ in nlp.costs], "rows_by_piece": nlp.constraint_sizes()}
        if not np.all(np.isfinite(x)):
            return PlanResult(Status.INVALID_OUTPUT, None, raw, iters, solve_s, build_s,
                              "solver returned NaN or inf", info)
        if status.has_plan and rounds[-1].get("added", 0):
            status, raw = Status.ERROR, f"{raw}; rows still violated after {cfg.lazy_rounds} rounds"
        traj = cfg.trajectory(scenario, prob.knot_t, prob.knots(x))
        if not traj.is_finite():
            return PlanResult(Status.INVALID_OUTPUT, None, raw, iters, solve_s, build_s,
                              "trajectory has NaN or inf", info)
        return PlanResult(status, traj, raw, iters, solve_s, build_s, "", info)


def _iterate_reporter(nlp: NLPBuilder, prob: "Problem", bnd: dict, phase: str):
    """fn(x, g) for ``listening``: the iterate's robustness variable (the root of the mission's encoding:
    the smooth stage's LSE robustness, the exact stage's lower bound) and its largest row violation."""
    root = nlp.offsets()["z"].start + prob.enc.root
    lbg, ubg = bnd["lbg"], bnd["ubg"]

    def fn(x: np.ndarray, g: np.ndarray) -> None:
        worst = float(max(np.max(lbg - g, initial=0.0), np.max(g - ubg, initial=0.0))) if g.size else 0.0
        report_anytime(robustness=float(x[root]), infeasibility=worst, phase=phase)

    return fn


# -------------------------------------------------------------------------------------------
# the problem, assembled from named pieces


class Problem:
    """The planner's NLP for one scenario and stage, with the rows it holds chosen round by round.

    Stage ``smooth`` (eq. 3, Def. 2): the mission on the eval grid (``eval_dt``), its positions
    as variables of their own (``q``, tied to the knots by the linear ``kinematics`` rows, so
    every nonlinear row touches three variables), LSE for every max block and keep-out.
    Stage ``exact`` (beyond the paper): the mission on the scenario's Ts grid, the grid the
    harness scores on; every max block fixed to the leaf that attains it at the smooth stage's
    plan (the witness time of each F, the branch of each or) and every keep-out to its witness
    face, so each row is exact and the root's value is a lower bound of the exact robustness
    that the solve maximises. Blocks the witnesses do not reach are left out. Positions are
    linear maps of the knots here (no q): with fixed faces most rows are linear.

    Variables: knot states per drone, axis and component (``knots``), ``q`` (smooth stage), one
    value per mission block (``z``). Lazy rows (big epigraph blocks of the mission, hull bounds)
    enter only where they can be active: at the start, where the start point is within
    ``lazy_margin_m`` of the block's value (hull: beyond ``hull_frac`` of the bound); after each
    solve every left-out row is evaluated at the solution and the violated ones, with their near
    neighbours, are added for a warm-started solve. When no left-out row is violated, the
    solution satisfies every row of the full problem, so it is the full problem's.
    """

    def __init__(self, scn: Scenario, cfg: "STLPlanner", stage: str = "smooth", start: np.ndarray | None = None,
                 r_hint: float = 0.0, seed: int = 0, attempt: int = 0):
        p = scn.params
        self.scn, self.cfg, self.stage = scn, cfg, stage
        self.exact = stage == "exact"
        self.c = float(cfg.c if cfg.c is not None else p.c)
        self.knot_t, smooth_t = cfg._grid(scn)
        dt = p.Ts if self.exact else cfg.eval_dt
        self.eval_t = np.linspace(0.0, p.T, p.n_steps) if self.exact else smooth_t
        scn.mission.check(dt, p.T)
        K, M, D, h = self.knot_t.size, self.eval_t.size, scn.n_drones, cfg.knot_dt
        self.K, self.M, self.D = K, M, D
        nb = 3 * D  # drone-axis blocks of 3K knot variables
        seg = np.minimum((self.eval_t / h + 1e-9).astype(int), K - 2)
        tau = self.eval_t - self.knot_t[seg]
        eye = scipy.sparse.identity(nb, format="csc")
        self.Wp = scipy.sparse.kron(eye, sample_map(h, tau, seg, K, "p"), format="csc")
        Wh, kinds = hull_weights(h, cfg.hull_splits)
        self.Hm = scipy.sparse.kron(eye, per_segment(Wh, K), format="csc")
        self.hull_bound = np.tile(np.where(kinds == "v", p.v_max, p.a_max), (K - 1) * nb)
        self.Jm = scipy.sparse.kron(eye, per_segment(jerk_weights(h), K), format="csc")
        if cfg.energy_weight > 0:  # eq. (4) on the smooth stage's grid in both stages: one objective
            seg_e = np.minimum((smooth_t / h + 1e-9).astype(int), K - 2)
            self.Wa = scipy.sparse.kron(eye, sample_map(h, smooth_t - self.knot_t[seg_e], seg_e, K, "a"),
                                        format="csc")

        if start is None:  # the timed route through each drone's targets
            start = knot_guess(scn, self.knot_t, cruise_mps=cfg.cruise_mps, margin_m=cfg.guess_margin_m, seed=seed,
                               jitter_m=cfg.guess_jitter_m, attempt=attempt).reshape(-1)
        self.x0 = np.array(start, float)  # (D, 3 axes, 3 comps, K): the variable layout
        self.lbx, self.ubx = np.full(self.x0.size, -np.inf), np.full(self.x0.size, np.inf)
        for d in range(D):
            for j in range(3):
                off = (d * 3 + j) * 3 * K
                fix = {off: scn.starts[d, j], off + K: 0.0, off + 2 * K: 0.0}
                if cfg.rest_at_end:
                    fix.update({off + 2 * K - 1: 0.0, off + 3 * K - 1: 0.0})
                for i, v in fix.items():
                    self.lbx[i] = self.ubx[i] = self.x0[i] = v
        self.free = self.lbx < self.ubx
        if self.exact:  # a trust region around the smooth plan's positions: the relaxation cannot wander
            self._trust(self.x0)
        self.enc = MissionEncoding(scn.mission, dt, M, self.c, epigraph=cfg.min_encoding == "epigraph" or self.exact,
                                   fan_in=10**9 if self.exact else cfg.fan_in,
                                   lazy_min_leaves=cfg.lazy_min_leaves if cfg.lazy else 10**12)
        q0 = self.Wp @ self.x0
        P0 = self._positions(q0)
        self.zb = float(np.ptp(scn.workspace.vertices, axis=0).max()) * 2.0  # block values are metres
        z0 = self._block_values(P0)
        self.witness = self.enc.witnesses(P0) if self.exact else None
        self.live = self._reached() if self.exact else set(range(len(self.enc.blocks)))
        self.n_x, self.n_q = self.x0.size, (0 if self.exact else q0.size)
        self.w0 = np.concatenate([self.x0, q0[: self.n_q], z0])

        # the working set: lazy mission rows near their block's value, hull rows near the bound
        self.sel: dict[int, list] = {}
        self.margin = cfg.exact_margin_m if self.exact else cfg.lazy_margin_m
        zf = np.maximum(z0, r_hint) + self.margin
        for n, blk in enumerate(self.enc.blocks):
            if blk.lazy and n in self.live:
                # geometry leaves may wait; other blocks' values are the mission's structure and never do
                self.sel[n] = [np.arange(v.size) if isinstance(ch, Blocks) else np.nonzero(v < zf[n])[0]
                               for ch, v in zip(blk.chunks, blk.leaf_values(P0, z0, self.exact))]
        self.hull_sel = (np.nonzero(np.abs(self.Hm @ self.x0) > cfg.hull_frac * self.hull_bound)[0]
                         if cfg.lazy else np.arange(self.hull_bound.size))

    def _trust(self, centre: np.ndarray) -> None:
        R = self.cfg.trust_m
        pos = np.zeros((self.D, 3, 3, self.K), bool)
        pos[:, :, 0, :] = True
        box = pos.reshape(-1) & self.free
        self.lbx[box], self.ubx[box] = centre[box] - R, centre[box] + R
        self.box = box

    def at_trust_bound(self, w: np.ndarray) -> bool:
        """Whether a position knot of w is on the trust region's edge; if so, centre the region there."""
        x = w[: self.n_x]
        hit = self.box & ((x <= self.lbx + 1e-6) | (x >= self.ubx - 1e-6))
        if hit.any():
            self._trust(x)
            return True
        return False

    def _reached(self) -> set[int]:
        """Blocks the root reaches when every max block follows its witness."""
        seen, todo = set(), [self.enc.root]
        while todo:
            n = todo.pop()
            if n in seen:
                continue
            seen.add(n)
            blk = self.enc.blocks[n]
            ids = [i for ch in blk.chunks if isinstance(ch, Blocks) for i in ch.ids]
            if blk.kind == MAX:  # only the witness leaf; it is a block when past the atoms
                ci, e = blk.locate(self.witness[n])
                ch = blk.chunks[ci]
                ids = [ch.ids[e]] if isinstance(ch, Blocks) else []
            todo.extend(ids)
        return seen

    def positions(self, w: np.ndarray) -> np.ndarray:
        """Positions (D, M, 3) on this stage's grid at the point w."""
        q = w[self.n_x:self.n_x + self.n_q] if self.n_q else self.Wp @ w[: self.n_x]
        return self._positions(q)

    def _positions(self, q: np.ndarray) -> np.ndarray:
        """q (D * 3 * M,) in the variable layout as positions (D, M, 3)."""
        return q.reshape(self.D, 3, self.M).transpose(0, 2, 1)

    def knots(self, w: np.ndarray) -> np.ndarray:
        return w[: self.n_x].reshape(self.D, 3, 3, self.K)

    def meeting_every_row(self, w: np.ndarray) -> np.ndarray:
        """w with each block's value lowered, where it is above it, to what w's positions give over every
        candidate row (less 1e-3, as the first start's values): a start that meets every mission row, the
        rows just added included. The last solution's values were maximised without those rows, and some of
        them are violated by metres there (a keep-out the first working set left out, crossed)."""
        out = np.array(w, float)
        zi = self.n_x + self.n_q
        out[zi:] = np.minimum(out[zi:], self._block_values(self.positions(w)))
        return out

    def _block_values(self, P: np.ndarray) -> np.ndarray:
        """Each block's value at positions P over every candidate row, 1 mm under (a start strictly inside)."""
        return np.clip(self.enc.values(P, exact=self.exact) - 1e-3, -self.zb, self.zb)

    def n_candidates(self) -> int:
        return int(sum(blk.size() if blk.lazy else 0 for blk in self.enc.blocks) + self.hull_bound.size)

    # assembly ------------------------------------------------------------------------------------
    def assemble(self) -> NLPBuilder:
        nlp = NLPBuilder()
        X, Q = kinematics(nlp, self)
        mission(nlp, self, Q, X)
        hull_bounds(nlp, self, X)
        if self.cfg.reg_weight > 0:
            regulariser(nlp, self, X)
        if self.cfg.energy_weight > 0:
            energy(nlp, self, X)
        return nlp

    def add_violated(self, w: np.ndarray, last: bool = False) -> int:
        """Add the left-out rows the solution w violates (and their neighbours); all of them if ``last``."""
        cfg, tol = self.cfg, 1e-6
        far = np.inf if cfg.last_margin_m is None else cfg.last_margin_m
        P, z = self.positions(w), w[self.n_x + self.n_q:]
        plans, violated = [], 0
        for n, sel in self.sel.items():
            for ci, v in enumerate(self.enc.blocks[n].leaf_values(P, z, self.exact)):
                out = np.ones(v.size, bool)
                out[sel[ci]] = False
                violated += int(np.count_nonzero(out & (v < z[n] - tol)))
                plans.append((n, ci, np.nonzero(out & ((v < z[n] + self.margin) | (last & (v < z[n] + far))))[0]))
        hv = np.abs(self.Hm @ w[: self.n_x])
        hout = np.ones(hv.size, bool)
        hout[self.hull_sel] = False
        violated += int(np.count_nonzero(hout & (hv > self.hull_bound * (1 + 1e-9))))
        if violated == 0:  # the solution satisfies every row of the full problem
            return 0
        added = 0
        for n, ci, new in plans:
            if new.size:
                self.sel[n][ci] = np.union1d(self.sel[n][ci], new)
                added += new.size
        last_frac = -np.inf if cfg.last_hull_frac is None else cfg.last_hull_frac
        hnew = np.nonzero(hout & ((hv > cfg.hull_frac * self.hull_bound)
                                  | (last & (hv > last_frac * self.hull_bound))))[0]
        self.hull_sel = np.union1d(self.hull_sel, hnew)
        return added + hnew.size


def kinematics(nlp: NLPBuilder, pb: Problem):
    """Knot states (start fixed, at rest at the end) and the positions they give on the stage's grid."""
    X = nlp.add_vars("knots", pb.n_x, pb.lbx, pb.ubx, pb.x0)
    if pb.n_q:
        # positions stay in the workspace's bounding box (implied by in(workspace), cheap as bounds):
        # a working set without the far walls' rows cannot send a drone away
        lo, hi = pb.scn.workspace.vertices.min(axis=0), pb.scn.workspace.vertices.max(axis=0)
        lb = np.broadcast_to(lo[None, :, None], (pb.D, 3, pb.M)).reshape(-1)
        ub = np.broadcast_to(hi[None, :, None], (pb.D, 3, pb.M)).reshape(-1)
        x0 = np.clip(pb.w0[pb.n_x:pb.n_x + pb.n_q], lb, ub)
        q = nlp.add_vars("q", pb.n_q, lb, ub, x0)
        nlp.add_constraints("kinematics", q - ca.mtimes(to_dm(pb.Wp), X), 0.0, 0.0)
    else:
        q = None  # positions are Wp @ X, folded into the mission's rows (``Affine.build``)
    return X, q


def mission(nlp: NLPBuilder, pb: Problem, q, X):
    """One value per block of the mission's encoding; the cost is minus the root's. Unreached blocks are fixed.
    ``q``: the positions' variables (smooth stage), or None: positions are ``pb.Wp @ X``."""
    enc = pb.enc
    z0 = pb.w0[pb.n_x + pb.n_q:]
    live = np.array([n in pb.live for n in range(len(enc.blocks))])
    Z = nlp.add_vars("z", len(enc.blocks), np.where(live, -pb.zb, z0), np.where(live, pb.zb, z0), z0)
    asm = Affine(pb.D, pb.M, len(enc.blocks))
    for n in sorted(pb.live):
        enc.emit(n, asm, pb.sel.get(n), pb.witness)
    g, lo, hi = asm.build(q, Z) if q is not None else asm.build(X, Z, p_map=pb.Wp)
    if g.numel():
        nlp.add_constraints("mission", g, lo, hi, keys=asm.keys)
    nlp.add_cost("robustness", -Z[enc.root])
    return Z


def hull_bounds(nlp: NLPBuilder, pb: Problem, X) -> None:
    """|v| <= v_max and |a| <= a_max on every segment: bounds on the Bernstein coefficients (working set)."""
    if pb.hull_sel.size:
        b = pb.hull_bound[pb.hull_sel]
        nlp.add_constraints("hull", ca.mtimes(to_dm(pb.Hm[pb.hull_sel]), X), -b, b, keys=pb.hull_sel.tolist())


def regulariser(nlp: NLPBuilder, pb: Problem, X) -> None:
    """Among equally robust plans the smoothest: the primitive's own cost, integral of jerk^2 (3-point Gauss, exact)."""
    nlp.add_cost("regulariser", pb.cfg.reg_weight * ca.sumsqr(ca.mtimes(to_dm(pb.Jm), X)))


def energy(nlp: NLPBuilder, pb: Problem, X) -> None:
    """Eq. (4): eps' Q eps with eps >= a^2 on the eval grid and Q = energy_weight * eval_dt * I.

    At the optimum eps = a^2 (the cost grows with eps >= 0), so the term is the weight times
    eval_dt times the sum of a^4 over samples, drones and axes, written without the slacks. On the
    eval grid, not only at knots: with knots alone the optimizer zeroes a at the knots and lets it
    swing in between.
    """
    acc = ca.mtimes(to_dm(pb.Wa), X)
    nlp.add_cost("energy", pb.cfg.energy_weight * pb.cfg.eval_dt * ca.sumsqr(acc**2))
