"""The exact mixed-integer STL planner (Raman et al. 2014; Belta and Sadraddini 2019), solved by HiGHS.

What is solved: maximise rho subject to rho <= robustness(mission) in the big-M encoding, over
the same motion model as ``stl``: a chain of jerk-optimal primitives through knot states
(position, velocity, acceleration per axis every ``knot_dt``), so that every position on the
scenario's Ts grid is a linear function of the knots (``towerbench.dynamics.knots``).

Encoding (lower-bound form, no auxiliary robustness variables): ``rho <= r(phi, k)`` is written
by recursion on the formula in negation normal form. A conjunction (and, G, inside a polytope:
the min over its faces) asks the same bound of every operand. A disjunction (or, F, outside a
polytope: the max over its faces) gets one binary per operand, at least one of them 1, and asks
``rho - M (1 - beta_i) <= r(operand_i)``. An affine leaf is one row. So the MILP's optimum is
the exact robustness of the discrete-time mission on the Ts grid, up to two stated
restrictions, each of which can only lower it:

* separation ``||p_i - p_j|| - d`` is replaced by ``||p_i - p_j||_inf - d`` (six binaries per
  pair and time: some axis and sign apart by d), which is never larger, so a MILP plan that is
  separated is separated in the exact sense;
* the start times an ``F`` may choose are those on a ``f_grid_s`` grid (the inner ``G`` of a
  reach holds on every Ts sample of its dwell);
* the atoms under a long ``G`` (workspace, obstacles and separation over the whole mission) hold
  on every Bernstein control point of the position on each knot segment (``hull_pos_splits``
  sub-intervals): by the convex-hull property on the whole segment, in continuous time, and with
  one face (or one axis and sign) chosen per segment.

|v| <= v_max and |a| <= a_max hold on the whole trajectory: every Bernstein coefficient of each
segment's velocity and acceleration is bounded (convex hull), as in ``stl``.

Lazy rows: those long-G atoms enter per (atom, segment), only where a solution comes within
``lazy_margin_m`` of rho (with ``lazy_neighbours`` segments on each side). Leaving rows out
relaxes the problem, so each round's optimum bounds the next from above (rho's upper bound
shrinks to it, and the big-M values with it); the rounds stop when the solution satisfies every
left-out row, and then it is the full problem's solution. HiGHS's status and dual bound of the
last round are reported verbatim, and the gap is the returned plan's to that bound; the harness
judges the plan with the exact robustness like any other.

Starts (each round is a fresh MILP, which HiGHS would otherwise search from nothing):

* ``carry_incumbent``: the last round's binaries, fixed, and a MIP over the new rows' binaries and
  the continuous columns (``carry_time_s``); failing that, an LP repair (the new binaries chosen
  where the last solution is furthest inside, every binary fixed, rho maximised);
* ``stl_start``: the ``stl`` plan (the same seed, inside the time budget) read off at the knot
  times, moved by an LP to the nearest chain that meets this motion model, and completed in each
  round by a MIP over the binaries with the chain fixed. The lazy rows that bind near it are in
  from the first round.

* ``polish`` (with ``stl_start``): before the first round, the completed stl chain is improved in the whole
  model, every lazy row in (``_Encoder.polish``): an LP over the continuous columns with every binary fixed, then
  a MIP over the disjunctions whose rows share a drone and knot with the LP's binding rows (a nonzero dual),
  widened while it gains nothing. Short of rho's bound, the stl plans of up to ``polish_starts`` initial routes
  are polished in turn (``polish_time_s``), and the best chain is the stl start: a plan that meets every row.

rho's upper bound in the model starts at the mission's a-priori bound (``_UpperBound``: what an inside atom can
give at most is its polytope's depth, 1 m for the paper's 2 m targets), so a start within ``mip_rel_gap`` of it
is proven optimal at once, and every big M is smaller by the difference to ``rho_cap``.

HiGHS gets the more robust of the starts. A plan cut short by the time limit is the more robust,
over every row (the left-out lazy ones included, ``_Encoder.full_rho``), of HiGHS's incumbent and
the completed stl chain; the run's info says which (``plan_from``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse

from towerbench.contract import PlanResult, Status, Trajectory, anytime_active, report_anytime, report_progress
from towerbench.dynamics.knots import (bernstein_weights, hull_weights, per_segment, sample_chain, sample_map,
                                      segment_columns)
from towerbench.optim.lazy import solve_lazily
from towerbench.options import check_instance, option
from towerbench.scenarios import Scenario
from towerbench.scenarios.geometry import chebyshev_center
from towerbench.stl.encoding import EncodingError, nnf
from towerbench.stl.formula import to_steps
from towerbench.stl.visitor import Visitor

_SOLVED = ("Optimal",)
_TIME = ("Time limit reached",)


@dataclass
class _Rows:
    """Sparse rows lo <= A x <= hi, built column by column as dicts."""

    cols: list = field(default_factory=list)
    vals: list = field(default_factory=list)
    lo: list = field(default_factory=list)
    hi: list = field(default_factory=list)

    def add(self, expr: dict, lo: float, hi: float) -> None:
        self.cols.append(np.fromiter(expr.keys(), int, len(expr)))
        self.vals.append(np.fromiter(expr.values(), float, len(expr)))
        self.lo.append(lo)
        self.hi.append(hi)

    def matrix(self, n_cols: int) -> scipy.sparse.csr_matrix:
        if not self.cols:
            return scipy.sparse.csr_matrix((0, n_cols))
        indptr = np.concatenate([[0], np.cumsum([c.size for c in self.cols])])
        return scipy.sparse.csr_matrix((np.concatenate(self.vals), np.concatenate(self.cols), indptr),
                                       shape=(len(self.cols), n_cols))


@dataclass
class STLMILPPlanner:
    """Big-M MILP of the mission over the knot chain, solved by HiGHS (highspy)."""

    # a time limit stops HiGHS at a moment that depends on the machine's speed, so one seed may give two
    # incumbents (towerbench.check_method then skips its same-seed check)
    deterministic = False
    name: str = "stl_milp"
    knot_dt: float = option(2.0, gt=0)  # knots every 2 s: the MILP's continuous variables (a coarser chain than stl's 1 s)
    f_grid_s: float = option(1.0, gt=0)  # the start times an F may pick
    hull_splits: int = option(1, ge=1)
    hull_pos_splits: int = option(1, ge=1)  # sub-intervals per segment on which the lazy atoms hold for every control point
    time_limit_s: float = option(300.0, gt=0)  # HiGHS's time limit, for all rounds together
    mip_rel_gap: float = option(1e-3, gt=0)
    big_m: float | None = option(None, gt=0)  # None: per row, the least M that is sound over the workspace's box
    rho_floor: float = option(20.0, gt=0)  # rho >= -rho_floor keeps the problem feasible when the mission is not
    rho_cap: float = option(5.0, gt=0)  # rho <= rho_cap (then the first round's optimum, an upper bound of every later one)
    lazy_margin_m: float = option(0.5, gt=0)
    lazy_window_s: float = option(5.0, gt=0)  # atoms under a G longer than this are lazy
    lazy_rounds: int = option(12, ge=1)
    lazy_neighbours: int = option(1, ge=0)  # an (atom, segment) that enters brings this many segments on each side
    reg_weight: float = option(0.0, ge=0)  # weight of the L1 norm of the knot accelerations: among equally robust plans, the calmest
    rest_at_end: bool = True
    threads: int = option(1, ge=1)
    heuristic_effort: float = option(0.5, ge=0, le=1)  # HiGHS's mip_heuristic_effort (its default is 0.05): incumbents matter most here
    mip_seed: bool = True  # the run's seed is HiGHS's random_seed (branching ties); otherwise it is 0
    # each lazy round after the first starts from the last one's solution, repaired into a complete start
    # (_Encoder.repaired_start: its binaries kept, the new rows' chosen where it is furthest inside, an LP over the
    # continuous columns), so a round does not search from nothing for what the last one found
    carry_incumbent: bool = True
    # the stl planner's plan (at the run's seed, within time_limit_s) as a start: its knot states at this chain's
    # knot times, moved by an LP to the nearest chain that meets this motion model, with the binaries that suit it
    # best. Every round starts from it when it is the better start, and a plan that ends at the time limit is the
    # best of it and the incumbent by their robustness over every row (lazy ones included)
    stl_start: bool = True
    carry_time_s: float = option(20.0, gt=0)  # carry_incumbent: the time the completion of a carried start may take
    # stl_start: before the first round, the completed stl chain is improved in the whole model (every lazy row in)
    # by a neighbourhood search (_Encoder.polish): an LP over the continuous columns with the binaries fixed, then a
    # MIP over the binaries that share a drone and knot with the LP's binding rows, for up to polish_time_s
    polish: bool = True
    polish_time_s: float = option(60.0, gt=0)
    polish_starts: int = option(3, ge=1)  # the stl plans polished at most: the run's seed's, then routes seeded from it

    def __post_init__(self):
        check_instance(self, "method")

    def validate(self, scenario: Scenario) -> None:
        """Raise ValueError if the grids do not fit the scenario or the mission has no MILP encoding."""
        p = scenario.params
        for key, dt in (("knot_dt", self.knot_dt), ("f_grid_s", self.f_grid_s)):
            n = p.T / dt
            if abs(n - round(n)) > 1e-6:
                raise ValueError(f"method.{key} must divide the horizon T = {p.T} (got {dt})")
            to_steps(dt, p.Ts, f"method.{key}")
        _check_encodable(nnf(scenario.mission))

    # ---------------------------------------------------------------------------------------
    def plan(self, scenario: Scenario, *, seed: int = 0) -> PlanResult:
        import highspy

        t0 = time.perf_counter()
        enc = _Encoder(scenario, self)
        run = _Rounds(self, enc, highspy, seed, build_s=time.perf_counter() - t0)
        if self.stl_start:
            run.start_from_stl(scenario)
        out = solve_lazily(self.lazy_rounds, run.solve, run.usable, run.grow)
        raw, info = run.raw, run.info
        if out.exhausted and enc.violated_count(run.x):
            raw += f"; lazy rows still violated after {self.lazy_rounds} rounds"
        x, rho, source = run.final()
        gap = run.gap(rho)
        traj = enc.trajectory(x) if x is not None else None
        msg = (f"HiGHS: {raw}; MILP robustness {rho:+.4f} ({source}), gap {gap}, dual bound "
               f"{info.get('mip_dual_bound'):.4f}" if x is not None else f"HiGHS: {raw}")
        return PlanResult(run.status, traj, raw, sum(r.get("mip_nodes", 0) for r in run.rounds), run.solve_s,
                          run.build_s, msg, {"rounds": run.rounds, "solver_robustness": rho, "plan_from": source,
                                             **info, **({"stl_start": run.stl_info} if self.stl_start else {}),
                                             "binaries": enc.n_bin, "lazy_rounds": len(run.rounds)},
                          claimed_robustness=rho, gap=gap)


class _Rounds:
    """The HiGHS solves of one plan, one per lazy round, for ``towerbench.optim.lazy.solve_lazily``."""

    def __init__(self, cfg: STLMILPPlanner, enc: "_Encoder", highspy, seed: int, build_s: float):
        self.cfg, self.enc, self.highspy, self.seed = cfg, enc, highspy, seed
        self.build_s, self.solve_s, self.rounds = build_s, 0.0, []
        self.raw, self.x, self.info, self.status = "not solved", None, {}, Status.ERROR
        self.last: dict | None = None  # the last round's binaries by key, for carry_incumbent
        self.anchor: np.ndarray | None = None  # stl_start: a knot chain (continuous columns) meeting the motion model
        self.anchor_x: np.ndarray | None = None  # and its completion in the latest round's model
        self.stl_info: dict = {}

    def start_from_stl(self, scenario: Scenario) -> None:
        """stl_start: plan with stl (within the time budget, counted in it) and keep its chain, moved onto this
        one's knots and motion model, as ``anchor``; with ``polish``, that chain improved in the whole model, and
        while the improved chain stays short of rho's bound (by more than mip_rel_gap) and polish_time_s lasts,
        the chains of up to polish_starts - 1 more stl plans (initial routes seeded from the run's seed) in turn:
        the anchor is the best of them."""
        from towerbench.methods.stl_planner import STLPlanner

        cfg, t = self.cfg, time.perf_counter()
        budget = max(1.0, cfg.time_limit_s - self.solve_s)
        info, tries = {}, []
        seeds = [self.seed] + [int(s) for s in np.random.SeedSequence([self.seed]).generate_state(
            max(0, cfg.polish_starts - 1) if cfg.polish else 0)]
        for n, seed in enumerate(seeds):
            if n and (time.perf_counter() - t > cfg.polish_time_s or (tries and self.enc.proven(max(tries)[0]))):
                break
            left = budget - (time.perf_counter() - t)
            res = STLPlanner(anytime=False, max_wall_time_s=max(1.0, left)).plan(scenario, seed=seed)
            one = {"seed": seed, "status": res.status.value, "time_s": round(time.perf_counter() - t, 3)}
            chain = None
            if res.trajectory is not None:
                read = self.enc.knots_of(res.trajectory)
                chain = self.enc.project(self.highspy, read, max(1.0, budget - (time.perf_counter() - t)))
                one["moved_m"] = (None if chain is None else
                                  round(float(np.abs(chain - read)[self.enc.x0:self.enc.x0 + self.enc.n_knots].max()), 4))
            if n == 0:
                info.update(status=one["status"], time_s=one["time_s"], moved_m=one.get("moved_m"))
            if chain is None:
                continue
            if cfg.polish:
                left = min(cfg.polish_time_s - (time.perf_counter() - t), budget - (time.perf_counter() - t))
                chain, rho, polished = self.enc.polished(self.highspy, chain, max(1.0, left))
                one.update(polished)
                info.setdefault("polish", []).append(one)
            tries.append((rho if cfg.polish else -np.inf, n, chain))
        if tries:
            self.anchor = max(tries, key=lambda c: (c[0], -c[1]))[2]  # a tie keeps the earlier
        if self.anchor is not None:  # the lazy rows that bind near it are in from the first round: those within
            # lazy_margin_m of its robustness without them (the lazy rows, the infinity norm above all, may give it
            # less, and rows within the margin of that would leave out the ones a plan this good needs)
            self.enc._encode()
            x = self.enc.completed(self.highspy, self.anchor, max(1.0, budget - (time.perf_counter() - t)))
            if x is not None:
                info["lazy_rows_in"] = self.enc.add_violated(x)
        self.solve_s += time.perf_counter() - t
        self.stl_info = info

    def solve(self, rnd: int) -> dict:
        cfg, enc = self.cfg, self.enc
        t1 = time.perf_counter()
        h = enc.model(self.highspy)
        h.setOptionValue("mip_rel_gap", float(cfg.mip_rel_gap))
        h.setOptionValue("threads", int(cfg.threads))
        h.setOptionValue("random_seed", int(self.seed % 2147483647) if cfg.mip_seed else 0)
        h.setOptionValue("output_flag", False)
        h.setOptionValue("mip_heuristic_effort", float(cfg.heuristic_effort))
        self.build_s += time.perf_counter() - t1
        carried, repair, starts = 0, None, []
        t_rep = time.perf_counter()  # the starts' LPs and MIPs are solving time, within the budget
        if self.anchor is not None:
            left = max(1.0, cfg.time_limit_s - self.solve_s - (time.perf_counter() - t_rep))
            self.anchor_x = enc.completed(self.highspy, self.anchor, left)
            if self.anchor_x is not None:
                starts.append((float(self.anchor_x[enc.rho]), "stl", self.anchor_x))
        # the carried start is not made where the stl start is already within mip_rel_gap of rho's bound
        if cfg.carry_incumbent and self.last is not None and not (starts and enc.proven(starts[0][0])):
            left = max(1.0, cfg.time_limit_s - self.solve_s - (time.perf_counter() - t_rep))
            start = enc.repaired_start(self.highspy, self.last, self.x, left)
            left = max(1.0, cfg.time_limit_s - self.solve_s - (time.perf_counter() - t_rep))
            better = enc.carried_start(self.highspy, self.last, min(left, cfg.carry_time_s), start)
            start = better if better is not None else start
            if start is not None:
                starts.append((float(start[enc.rho]), "carried", start))
                carried = len(self.last)
        self.solve_s += time.perf_counter() - t_rep
        if starts:
            repair, origin, start = max(starts, key=lambda c: c[0])
            # a complete start (every column): HiGHS takes it as the incumbent as it is, with no sub-MIP
            h.setSolution(start.size, np.arange(start.size, dtype=np.int32), start)
            report_anytime(robustness=repair, bound=self._bound(np.inf), phase=f"lazy round {rnd + 1} start ({origin})")
        left = cfg.time_limit_s - self.solve_s
        h.setOptionValue("time_limit", float(max(1.0, left)))
        report_progress(f"HiGHS, lazy round {rnd + 1}: {h.getNumRow()} rows, {h.getNumCol()} columns, "
                        f"{max(1.0, left):.0f} s left")
        t2 = time.perf_counter()
        if anytime_active():
            h.cbMipImprovingSolution.subscribe(self._incumbent, rnd + 1)
        h.run()
        self.solve_s += time.perf_counter() - t2
        raw = self.raw = h.modelStatusToString(h.getModelStatus())
        hinfo = h.getInfo()
        has_sol = hinfo.primal_solution_status == 2  # kSolutionStatusFeasible
        info = self.info = {"mip_gap": float(hinfo.mip_gap) if has_sol else None,
                            "mip_dual_bound": float(hinfo.mip_dual_bound),
                            "objective": float(hinfo.objective_function_value) if has_sol else None,
                            "mip_nodes": int(hinfo.mip_node_count)}
        self.rounds.append({"round": rnd + 1, "status": raw, "binaries": enc.n_bin, "rows": enc.n_rows,
                            "columns": enc.n_cols, "solve_s": round(time.perf_counter() - t2, 3), **info,
                            **({"carried_binaries": carried} if cfg.carry_incumbent else {}),
                            **({"start_robustness": repair} if cfg.carry_incumbent or cfg.stl_start else {})})
        if not has_sol:
            self.status = Status.TIMEOUT if raw in _TIME else (Status.INFEASIBLE if raw == "Infeasible" else Status.ERROR)
            self.x = None
            return {"ok": False}
        self.x = np.asarray(h.getSolution().col_value)[:enc.n_cols]
        self.last = {key: float(round(v)) for key, v in zip(enc.bin_keys, self.x[enc.n_cont:])}
        report_anytime(robustness=float(self.x[enc.rho]), bound=self._bound(hinfo.mip_dual_bound),
                       phase=f"lazy round {rnd + 1}: {raw}")
        if raw in _SOLVED:  # rows are only added: this optimum bounds every later round's
            enc.rho_hi = min(enc.rho_hi, float(hinfo.mip_dual_bound) + 1e-6)
        self.status = Status.SOLVED if raw in _SOLVED else (Status.TIMEOUT if raw in _TIME else Status.ERROR)
        return {"ok": True}

    def final(self) -> tuple[np.ndarray | None, float | None, str]:
        """The plan to return, its robustness in the MILP's terms over every row, and where it comes from.

        The last round's solution, unless stl_start's chain, completed in the same round's model, is more robust
        over every row (the lazy ones left out included): then that chain (a plan cut short by the time limit)."""
        enc, cands = self.enc, []
        if self.x is not None:
            cands.append((enc.full_rho(self.x), "HiGHS", self.x))
        if self.anchor_x is not None:
            cands.append((enc.full_rho(self.anchor_x), "stl start", self.anchor_x))
        if not cands:
            return None, None, "none"
        rho, source, x = max(cands, key=lambda c: c[0])  # a tie keeps HiGHS's
        return x, rho, source

    def gap(self, rho: float | None) -> float | None:
        """The relative gap of the returned plan's rho (over every row) to the last round's dual bound, or to rho's
        bound in the model where lower: each round's model leaves rows out, so its bound is one of the whole
        problem. With reg_weight, HiGHS's own (its objective is not rho alone)."""
        if rho is None:
            return None
        if self.cfg.reg_weight > 0:
            return self.info.get("mip_gap")
        dual = self.info.get("mip_dual_bound")
        bound = self._bound(dual if dual is not None and np.isfinite(dual) else np.inf)
        return float(abs(bound - rho) / abs(rho)) if rho != 0 else float("inf")

    def _bound(self, dual_bound: float) -> float | None:
        """HiGHS's dual bound of the objective, which bounds rho only when rho is the whole objective, or rho's
        upper bound in the model if lower (a start, or an incumbent found before HiGHS has a dual bound)."""
        return float(min(dual_bound, self.enc.rho_hi)) if self.cfg.reg_weight == 0 else None

    def _incumbent(self, e) -> None:
        """HiGHS found a better incumbent: its rho and the dual bound (within this lazy round's rows)."""
        out = e.data_out
        sol = np.asarray(out.mip_solution)
        rho = float(sol[self.enc.rho]) if sol.size > self.enc.rho else None
        report_anytime(robustness=rho, bound=self._bound(out.mip_dual_bound), phase=f"lazy round {e.user_data} incumbent")

    @staticmethod
    def usable(step: dict) -> bool:
        return step["ok"]

    def grow(self, step: dict, rnd: int) -> bool:
        t3 = time.perf_counter()
        added = self.enc.add_violated(self.x)
        self.build_s += time.perf_counter() - t3
        self.rounds[-1]["added"] = added
        return not (added == 0 or self.raw in _TIME)


def _check_encodable(node) -> None:
    _Encodable().visit(node)


class _Encodable(Visitor):
    """Refuses, at the first node in pre-order, what the MILP cannot encode (on the nnf formula)."""

    def unhandled(self, node):
        raise EncodingError(f"stl_milp has no encoding for {type(node).__name__}: {node}")

    def visit_not(self, node):
        if node.phi.op != "separation":
            raise EncodingError(f"stl_milp cannot encode {node}")
        raise EncodingError(f"stl_milp cannot encode a negated separation (a norm below a bound): {node}")

    def visit_polytope(self, node):
        pass

    visit_separation = visit_polytope

    def visit_and(self, node):
        for c in node.children:
            self.visit(c)

    visit_or = visit_always = visit_eventually = visit_and


class _LazyAtoms(Visitor):
    """The atoms under a G longer than ``window_s``: ``visit(node, under_long_g)`` adds their ids to ``ids``."""

    def __init__(self, window_s: float):
        self.window_s, self.ids = window_s, set()

    def visit_polytope(self, node, under_long_g: bool) -> None:
        if under_long_g:
            self.ids.add(id(node))

    visit_separation = visit_polytope

    def visit_always(self, node, under_long_g: bool) -> None:
        self.visit(node.phi, under_long_g or (node.b - node.a) > self.window_s)

    def visit_and(self, node, under_long_g: bool) -> None:
        for c in node.children:
            self.visit(c, under_long_g)

    visit_or = visit_eventually = visit_not = visit_until = visit_and


class _LowerBound(Visitor):
    """A lower bound of r(node) at any time, for positions in the workspace's box (the big-M's input).

    ``face_low(a, b)`` is the least value of b - a . p over the box.
    """

    def __init__(self, face_low):
        self.face_low = face_low

    def visit_polytope(self, node) -> float:
        lows = [self.face_low(node.A[i], node.b[i]) if node.inside else self.face_low(-node.A[i], -node.b[i])
                for i in range(node.A.shape[0])]
        return min(lows) if node.inside else max(lows)

    def visit_separation(self, node) -> float:
        return float(-node.d)  # the infinity norm is >= 0

    def visit_and(self, node) -> float:
        return min(self.visit(c) for c in node.phis)

    def visit_or(self, node) -> float:
        return max(self.visit(c) for c in node.phis)

    def visit_always(self, node) -> float:
        return self.visit(node.phi)

    visit_eventually = visit_not = visit_always


class _UpperBound(Visitor):
    """An upper bound of r(node, k) that holds for every trajectory, in the MILP's semantics: the robustness of an
    inside atom is at most the depth of the polytope's deepest point, max over p of min_i (b_i - a_i . p) (one LP
    per polytope, over all of space); an outside atom or a separation bounds nothing (+inf). ``visit(node, k)``
    follows the encoder's windows, so a G whose window is empty at k (which asks nothing) bounds nothing either."""

    def __init__(self, encoder: "_Encoder"):
        self.enc, self._memo, self._depth = encoder, {}, {}

    def visit(self, node, *args):
        key = (id(node), *args)
        if key not in self._memo:  # the node is kept beside its value, so that its id is not another's meanwhile
            self._memo[key] = (node, super().visit(node, *args))
        return self._memo[key][1]

    def visit_polytope(self, node, k: int) -> float:
        if not node.inside:
            return np.inf
        key = (node.A.tobytes(), node.b.tobytes())
        if key not in self._depth:  # the rows are unit (Polytope normalises them): the depth is the Chebyshev radius
            radius = chebyshev_center(node.A, node.b)[1]
            if np.isnan(radius):
                raise RuntimeError(f"stl_milp: the Chebyshev LP of {node} failed")
            self._depth[key] = radius if radius > -np.inf else np.inf  # empty: bound nothing rather than guess
        return self._depth[key]

    def visit_separation(self, node, k: int) -> float:
        return np.inf

    def visit_and(self, node, k: int) -> float:
        return min((self.visit(c, k) for c in node.phis), default=np.inf)

    def visit_or(self, node, k: int) -> float:
        return max((self.visit(c, k) for c in node.phis), default=np.inf)

    def visit_always(self, node, k: int) -> float:
        return min((self.visit(node.phi, kk) for kk in self.enc._window(node, k)), default=np.inf)

    def visit_eventually(self, node, k: int) -> float:
        return max((self.visit(node.phi, kk) for kk in self.enc._f_times(node, k)), default=np.inf)


class _Encoder(Visitor):
    """Columns: rho, the knot chain [drone][axis][p(K), v(K), a(K)], the L1 slacks, then binaries."""

    def __init__(self, scn: Scenario, cfg: STLMILPPlanner):
        self.scn, self.cfg = scn, cfg
        p = scn.params
        self.Ts, self.N = p.Ts, p.n_steps
        self.K = int(round(p.T / cfg.knot_dt)) + 1
        self.knot_t = np.linspace(0.0, p.T, self.K)
        self.D = scn.n_drones
        self.rho = 0
        self.x0 = 1
        self.n_knots = self.D * 3 * 3 * self.K
        self.slack0 = self.x0 + self.n_knots
        self.n_cont = self.slack0 + (self.D * 3 * self.K if cfg.reg_weight > 0 else 0)
        self.n_cols = self.n_cont
        lo, hi = scn.workspace.vertices.min(axis=0), scn.workspace.vertices.max(axis=0)
        self.formula = nnf(scn.mission)
        # position of drone d, axis x at every Ts sample: sparse (N, 3K) over its block
        t = np.linspace(0.0, p.T, self.N)
        seg = np.clip(np.searchsorted(self.knot_t, t, side="right") - 1, 0, self.K - 2)
        pmap = sample_map(cfg.knot_dt, t - self.knot_t[seg], seg, self.K, "p").tocsr()
        pmap.data[np.abs(pmap.data) < 1e-12] = 0.0  # round-off of the primitive's weights
        pmap.eliminate_zeros()
        self.pmap = pmap
        self.box = (lo, hi)
        self.seg_steps = int(round(cfg.knot_dt / p.Ts))
        u = np.linspace(0.0, 1.0, cfg.hull_pos_splits + 1)
        cpw = np.vstack([bernstein_weights(cfg.knot_dt, 5, "p", u0, u1) for u0, u1 in zip(u[:-1], u[1:])])
        cpw[np.abs(cpw) < 1e-12] = 0.0
        self.cp_W = cpw  # (splits * 6, 6) over (p0, v0, a0, p1, v1, a1)
        self.rho_hi = cfg.rho_cap
        # the a-priori bound (the deepest point of the polytopes the mission must be inside): a round whose
        # incumbent comes within mip_rel_gap of it is proven optimal, and every big M is smaller by the difference
        self.rho_bound = _UpperBound(self).visit(self.formula, 0)
        self.rho_hi = float(max(-cfg.rho_floor, min(cfg.rho_cap, self.rho_bound)))
        self.fixed = _Rows()
        self._dynamics(lo, hi)
        self.active: set = set()  # (id(atom), segment) of the lazy atoms in the model
        lazy = _LazyAtoms(cfg.lazy_window_s)
        lazy.visit(self.formula, False)
        self._lazy_ids: set = lazy.ids

    # -- columns ----------------------------------------------------------------------------
    def col(self, d: int, axis: int, what: int, k: int) -> int:
        return self.x0 + ((d * 3 + axis) * 3 + what) * self.K + k

    def pos(self, d: int, k: int) -> list[dict]:
        """Per axis, the position of drone d at sample k as {column: weight}."""
        out = []
        r0, r1 = self.pmap.indptr[k], self.pmap.indptr[k + 1]
        cols, vals = self.pmap.indices[r0:r1], self.pmap.data[r0:r1]
        for axis in range(3):
            base = self.col(d, axis, 0, 0)
            out.append({base + int(c): float(v) for c, v in zip(cols, vals)})
        return out

    # -- the motion model -------------------------------------------------------------------
    def _dynamics(self, lo, hi) -> None:
        cfg, prm, R = self.cfg, self.scn.params, self.fixed
        W, kinds = hull_weights(cfg.knot_dt, cfg.hull_splits)
        W[np.abs(W) < 1e-12] = 0.0
        H = per_segment(W, self.K).tocsr()
        H.eliminate_zeros()
        bound = np.tile(np.where(kinds == "v", prm.v_max, prm.a_max), self.K - 1)
        for d in range(self.D):
            for axis in range(3):
                base = self.col(d, axis, 0, 0)
                for r in range(H.shape[0]):
                    a, b = H.indptr[r], H.indptr[r + 1]
                    R.add({base + int(c): float(v) for c, v in zip(H.indices[a:b], H.data[a:b])}, -bound[r], bound[r])
        self.col_lo = np.full(self.n_cont, -np.inf)
        self.col_hi = np.full(self.n_cont, np.inf)
        self.col_lo[self.rho] = -cfg.rho_floor
        for d in range(self.D):
            start = self.scn.home_of(d + 1).start
            for axis in range(3):
                for k in range(self.K):
                    c = self.col(d, axis, 0, k)
                    self.col_lo[c], self.col_hi[c] = lo[axis], hi[axis]
                    for what, bnd in ((1, prm.v_max), (2, prm.a_max)):
                        c = self.col(d, axis, what, k)
                        self.col_lo[c], self.col_hi[c] = -bnd, bnd
                for what in range(3):
                    c = self.col(d, axis, what, 0)
                    self.col_lo[c] = self.col_hi[c] = start[axis] if what == 0 else 0.0
                if cfg.rest_at_end:
                    for what in (1, 2):
                        c = self.col(d, axis, what, self.K - 1)
                        self.col_lo[c] = self.col_hi[c] = 0.0
                if cfg.reg_weight > 0:  # s >= |a| at every knot
                    for k in range(self.K):
                        s = self.slack0 + (d * 3 + axis) * self.K + k
                        self.col_lo[s] = 0.0
                        a = self.col(d, axis, 2, k)
                        R.add({s: 1.0, a: -1.0}, 0.0, np.inf)
                        R.add({s: 1.0, a: 1.0}, 0.0, np.inf)

    # -- the mission ------------------------------------------------------------------------
    def model(self, highspy):
        """The MILP with the rows that are active now, as a highspy.Highs."""
        self._encode()
        h = highspy.Highs()
        h.passModel(self._lp(highspy))
        return h

    def _encode(self) -> None:
        """The rows of the mission that are active now, and the model's arrays (``self._arrays``)."""
        self.rows = _Rows()
        self.n_bin = 0
        self.n_cols = self.n_cont
        self.bin_keys: list = []  # per binary column (from n_cont on), a key that names it in every round's model
        self._n_disj = 0
        self._atoms: dict = {}
        self._atom_segs: dict = {}  # per lazy atom, the segments on which the mission asks for it
        self._shared: dict = {}
        self._groups: list = []  # the binary columns of each disjunction (at least one of them 1)
        self._emitted: set = set()
        self._bound(self.formula, 0, {self.rho: 1.0}, 0.0)
        self.col_hi[self.rho] = self.rho_hi
        A = scipy.sparse.vstack([self.fixed.matrix(self.n_cols), self.rows.matrix(self.n_cols)]).tocsc()
        lo_r = np.concatenate([self.fixed.lo, self.rows.lo]) if self.rows.lo else np.asarray(self.fixed.lo, float)
        hi_r = np.concatenate([self.fixed.hi, self.rows.hi]) if self.rows.hi else np.asarray(self.fixed.hi, float)
        self.n_rows = A.shape[0]
        cost = np.zeros(self.n_cols)
        cost[self.rho] = 1.0
        if self.cfg.reg_weight > 0:
            cost[self.slack0:self.n_cont] = -self.cfg.reg_weight * self.cfg.knot_dt
        self._arrays = A, lo_r, hi_r, cost

    def _lp(self, highspy, fixed: np.ndarray | None = None):
        """The model of the last ``_encode`` as a HighsLp; with ``fixed`` (a value per binary), the LP in which
        every binary is fixed at its value and no column is integer."""
        A, lo_r, hi_r, cost = self._arrays
        clo = np.concatenate([self.col_lo, np.zeros(self.n_bin)])
        chi = np.concatenate([self.col_hi, np.ones(self.n_bin)])
        if fixed is not None:
            clo[self.n_cont:] = chi[self.n_cont:] = fixed
        kind = highspy.HighsVarType.kContinuous if fixed is not None else highspy.HighsVarType.kInteger
        return _highs_lp(highspy, A, cost, clo, chi, lo_r, hi_r, maximize=True,
                         integrality=[highspy.HighsVarType.kContinuous] * self.n_cont + [kind] * self.n_bin)

    def carried_start(self, highspy, last: dict, time_limit: float, start: np.ndarray | None = None
                      ) -> np.ndarray | None:
        """A complete start for this round with the last round's binaries ``last`` fixed: the best solution a MIP
        over the new binaries and the continuous columns finds within ``time_limit``, from ``start`` (a solution
        with those binaries, such as the repaired one) if given; None if it found none."""
        fix = {self.n_cont + i: last[key] for i, key in enumerate(self.bin_keys) if key in last}
        return self._restricted(highspy, fix, time_limit, start)

    def repaired_start(self, highspy, last: dict, x: np.ndarray, time_limit: float) -> np.ndarray | None:
        """A complete start for this round from the last round's solution ``x`` and binaries ``last``.

        The binaries of the last round keep their values; each new one (an atom on a segment that entered in
        this round) takes the face, or the axis and sign, on which ``x`` is furthest inside, on the hull of the
        segment. With every binary fixed, an LP over the continuous columns maximises rho: the trajectory is
        moved to meet the new rows as well as it can with those choices, and rho may go down (to -rho_floor)
        but the LP stays feasible, as ``x`` itself meets every row of those choices at some rho. None if the LP
        did not give an optimum within ``time_limit``."""
        CP = self.control_points(x)
        vals = np.empty(self.n_bin)
        for i, key in enumerate(self.bin_keys):
            vals[i] = last[key] if key in last else self._choice(key, CP)
        return self._fixed_lp(highspy, np.concatenate([x[:self.n_cont], vals]), time_limit)[0]

    def knots_of(self, traj: Trajectory) -> np.ndarray:
        """The continuous columns (rho 0) of ``traj``'s positions, velocities and accelerations at the knot times."""
        x = np.zeros(self.n_cont)
        idx = np.round(self.knot_t / self.Ts).astype(int)
        for d in range(self.D):
            for axis in range(3):
                for what, arr in enumerate((traj.p, traj.v, traj.a)):
                    c = self.col(d, axis, what, 0)
                    x[c:c + self.K] = arr[d, idx, axis]
        return x

    def project(self, highspy, xk: np.ndarray, time_limit: float) -> np.ndarray | None:
        """The knot chain nearest to ``xk`` (the sum of |x - xk| over every knot state) that meets the motion
        model's rows and bounds; None if the LP gave no optimum within ``time_limit``."""
        n, m = self.n_cont, self.n_knots
        F = self.fixed.matrix(n)
        E = scipy.sparse.csr_matrix((np.ones(m), (np.arange(m), np.arange(self.x0, self.x0 + m))), shape=(m, n))
        S = scipy.sparse.identity(m, format="csr")
        A = scipy.sparse.vstack([scipy.sparse.hstack([F, scipy.sparse.csr_matrix((F.shape[0], m))]),
                                 scipy.sparse.hstack([E, -S]), scipy.sparse.hstack([E, S])]).tocsc()
        target = xk[self.x0:self.x0 + m]
        lo_r = np.concatenate([self.fixed.lo, np.full(m, -np.inf), target])  # x - s <= xk <= x + s
        hi_r = np.concatenate([self.fixed.hi, target, np.full(m, np.inf)])
        clo = np.concatenate([self.col_lo, np.zeros(m)])
        chi = np.concatenate([self.col_hi, np.full(m, np.inf)])
        clo[self.rho] = chi[self.rho] = 0.0
        lp = _highs_lp(highspy, A, np.concatenate([np.zeros(n), np.ones(m)]), clo, chi, lo_r, hi_r)
        h = self._highs(highspy, time_limit)
        h.passModel(lp)
        h.run()
        if h.modelStatusToString(h.getModelStatus()) not in _SOLVED:
            return None
        return np.clip(np.asarray(h.getSolution().col_value, float)[:n], self.col_lo, self.col_hi)

    def completed(self, highspy, chain: np.ndarray, time_limit: float) -> np.ndarray | None:
        """A complete solution of the current model with the knot chain fixed at ``chain``: the binaries and the
        largest rho the rows allow for it (a MIP over them alone); None if none was found within ``time_limit``."""
        fix = {c: chain[c] for c in range(self.n_cont) if c != self.rho}
        return self._restricted(highspy, fix, time_limit)

    def _restricted(self, highspy, fix: dict, time_limit: float, start: np.ndarray | None = None
                    ) -> np.ndarray | None:
        """The best solution HiGHS finds within ``time_limit`` for the current model with the columns in ``fix``
        fixed at their values (from ``start``, if given), binaries rounded; None if it found none."""
        lp = self._lp(highspy)
        lo, hi = np.asarray(lp.col_lower_, float), np.asarray(lp.col_upper_, float)
        cols = np.fromiter(fix.keys(), int, len(fix))
        lo[cols] = hi[cols] = np.fromiter(fix.values(), float, len(fix))
        lp.col_lower_, lp.col_upper_ = lo, hi
        h = self._highs(highspy, time_limit)
        h.passModel(lp)
        if start is not None:
            h.setSolution(start.size, np.arange(start.size, dtype=np.int32), start)
        h.run()
        if h.getInfo().primal_solution_status != 2:
            return None
        out = np.asarray(h.getSolution().col_value, float)
        out[self.n_cont:] = np.round(out[self.n_cont:])
        return out

    def polished(self, highspy, chain: np.ndarray, time_limit: float) -> tuple[np.ndarray, float, dict]:
        """``chain`` (continuous columns) improved by ``polish`` in the whole model, every lazy row in: a chain
        that meets every row at the returned rho (-inf if it could not be completed), and what the search did. The
        model's active rows are as before."""
        t0 = time.perf_counter()
        active = set(self.active)
        self._encode()
        self.active = {(key, seg) for key, segs in self._atom_segs.items() for seg in segs}
        self._encode()
        x = self.completed(highspy, chain, time_limit)
        info, rho = {"rows": self.n_rows, "binaries": self.n_bin}, -np.inf
        if x is not None:
            info["from"] = round(float(x[self.rho]), 4)
            x, info["steps"] = self.polish(highspy, x, max(1.0, time_limit - (time.perf_counter() - t0)))
            rho = float(x[self.rho])
            info["to"] = round(rho, 4)
            chain = x[:self.n_cont].copy()
        self.active = active
        self._encode()
        info["polish_s"] = round(time.perf_counter() - t0, 3)
        return chain, rho, info

    def polish(self, highspy, x: np.ndarray, time_limit: float, max_width: int = 8) -> tuple[np.ndarray, int]:
        """A better solution of the current model near ``x`` (a complete one), and the number of MIPs solved.

        Each step fixes every binary of ``x`` and maximises rho over the continuous columns (an LP: rho can only
        rise); the rows that bind at its optimum (a nonzero dual) name the drones and knots where rho is lost. A
        MIP then frees every disjunction whose rows touch those drones within ``width`` knots of them, the other
        binaries fixed, from the LP's solution. A MIP that gains sets the width back to 1; one that does not
        doubles it, and the search ends past ``max_width``, at rho_hi (within mip_rel_gap), or at the time limit."""
        t_end = time.perf_counter() + time_limit
        A = self._arrays[0].tocsr()
        K, nc = self.K, self.n_cont
        NZ = A.copy()
        NZ.data[:] = 1.0
        knot = np.arange(self.n_knots)
        cell = (knot // (9 * K)) * K + knot % K  # the (drone, knot) of each knot column
        to_cell = scipy.sparse.csr_matrix((np.ones(self.n_knots), (self.x0 + knot, cell)), shape=(A.shape[1], self.D * K))
        row_cells = (NZ @ to_cell).tocsr()
        bin_cells = (NZ[:, nc:].T @ row_cells).tocsr()
        group = np.empty(self.n_bin, int)
        for g, cols in enumerate(self._groups):
            group[np.asarray(cols) - nc] = g
        width, mips = 1, 0
        while (left := t_end - time.perf_counter()) > 0:
            y, binding = self._fixed_lp(highspy, x, left)
            if y is None:
                break
            x = y
            if self.proven(x[self.rho]):
                break
            hit = np.zeros((self.D, K), bool)
            for c in np.flatnonzero(np.asarray(row_cells[binding].sum(axis=0)).ravel()):
                d, k = divmod(int(c), K)
                hit[d, max(0, k - width):k + width + 1] = True
            touched = np.flatnonzero(bin_cells @ hit.ravel().astype(float))
            free = np.isin(group, np.unique(group[touched]))
            fix = {nc + int(i): x[nc + i] for i in np.flatnonzero(~free)}
            z = self._restricted(highspy, fix, max(1.0, t_end - time.perf_counter()), start=x)
            mips += 1
            if z is not None and z[self.rho] > x[self.rho] + 1e-6:
                x, width = z, 1
                report_anytime(robustness=float(x[self.rho]), bound=float(self.rho_hi), phase="stl start polish")
            elif (width := 2 * width) > max_width:
                break
        return x, mips

    def proven(self, rho: float) -> bool:
        """Whether rho is within mip_rel_gap of rho's upper bound in the model (then optimal, if every row holds)."""
        return bool(np.isfinite(rho) and self.rho_hi - rho <= self.cfg.mip_rel_gap * abs(rho))

    def _fixed_lp(self, highspy, x: np.ndarray, time_limit: float) -> tuple[np.ndarray | None, np.ndarray]:
        """The LP with every binary fixed at its value in ``x``: its optimum (binaries as in ``x``) and the rows
        with a nonzero dual there; (None, []) if it gave no optimum within ``time_limit``."""
        h = self._highs(highspy, time_limit)
        h.passModel(self._lp(highspy, fixed=x[self.n_cont:]))
        h.run()
        if h.modelStatusToString(h.getModelStatus()) not in _SOLVED:
            return None, np.zeros(0, int)
        sol = h.getSolution()
        y = np.asarray(sol.col_value, float)
        y[self.n_cont:] = x[self.n_cont:]
        return y, np.flatnonzero(np.abs(np.asarray(sol.row_dual)) > 1e-9)

    def _highs(self, highspy, time_limit: float):
        h = highspy.Highs()
        h.setOptionValue("output_flag", False)
        h.setOptionValue("threads", int(self.cfg.threads))  # HiGHS's thread pool keeps the size it started with
        h.setOptionValue("time_limit", float(time_limit))
        h.setOptionValue("mip_rel_gap", float(self.cfg.mip_rel_gap))
        return h

    def full_rho(self, x: np.ndarray) -> float:
        """A lower bound of the robustness the whole model (every lazy row in) grants ``x``, a solution of the
        current one: its rho, or less where a left-out atom's hull value is lower."""
        CP = self.control_points(x)
        rho = float(x[self.rho])
        low = min([float(self._hull_values(node, CP)[sorted(self._atom_segs[key])].min())
                   for key, node in self._atoms.items()], default=np.inf)
        return rho if low >= rho - 1e-6 else low  # within violated_count's tolerance, the rows hold at rho

    def _choice(self, key, CP: np.ndarray) -> float:
        """1.0 if the binary ``("atom", (id(atom), seg), i)`` names the face (or the axis and sign) on which the
        control points ``CP`` of segment seg are furthest inside (so that the new atom holds at the largest
        value ``CP`` allows), else 0.0."""
        _, (atom_id, seg), i = key
        node = self._atoms[atom_id]
        if node.op == "polytope":  # outside: some face i with a_i . p - b_i >= rho on every control point
            margin = (CP[node.drone, seg] @ node.A.T - node.b[None, :]).min(axis=0)
        else:  # separation: some axis and sign s with s (p_i - p_j) - d >= rho on every control point
            diff = CP[node.i, seg] - CP[node.j, seg]
            margin = np.stack([diff.min(axis=0), (-diff).min(axis=0)], axis=1).reshape(-1)
        return 1.0 if i == int(np.argmax(margin)) else 0.0

    def _binary(self, key) -> int:
        c = self.n_cols
        self.n_cols += 1
        self.n_bin += 1
        self.bin_keys.append(key)
        return c

    def _bound(self, node, k: int, expr: dict, const: float) -> None:
        """Rows that make ``expr + const <= r(node, k)`` (expr over columns)."""
        self.visit(node, k, expr, const)

    def visit_polytope(self, node, k: int, expr: dict, const: float) -> None:
        if id(node) in self._lazy_ids:  # on the hull of its knot segment, once the segment is active
            self._atoms.setdefault(id(node), node)
            seg = min(k // self.seg_steps, self.K - 2)
            self._atom_segs.setdefault(id(node), set()).add(seg)
            key = (id(node), seg, tuple(sorted(expr.items())), const)
            if (id(node), seg) in self.active and key not in self._emitted:
                self._emitted.add(key)
                self._atom_hull(node, seg, expr, const)
            return
        self._atom(node, k, expr, const)

    visit_separation = visit_polytope

    def visit_and(self, node, k: int, expr: dict, const: float) -> None:
        for c in node.phis:
            self._bound(c, k, expr, const)

    def visit_or(self, node, k: int, expr: dict, const: float) -> None:
        self._disjunction([(c, k) for c in node.phis], expr, const)

    def _window(self, node, k: int) -> list[int]:
        ka, kb = round(node.a / self.Ts), round(node.b / self.Ts)
        return [k + j for j in range(ka, kb + 1) if k + j < self.N]

    def visit_always(self, node, k: int, expr: dict, const: float) -> None:
        for kk in self._window(node, k):
            self._bound(node.phi, kk, expr, const)

    def _f_times(self, node, k: int) -> list[int]:
        """The samples an F at k may pick: those of its window on the f grid (the window's first if none is)."""
        ks = self._window(node, k)
        step = max(1, round(self.cfg.f_grid_s / self.Ts))
        return [kk for kk in ks if kk % step == 0] or ks[:1]

    def visit_eventually(self, node, k: int, expr: dict, const: float) -> None:
        self._disjunction([(node.phi, kk) for kk in self._f_times(node, k)], expr, const)

    def _disjunction(self, items, expr, const) -> None:
        if len(items) == 1:
            self._bound(items[0][0], items[0][1], expr, const)
            return
        # the traversal makes the same disjunctions in the same order each round (lazy atoms make none): their
        # binaries are named by their rank
        betas = [self._binary(("or", self._n_disj + i)) for i in range(len(items))]
        self._n_disj += len(items)
        self._groups.append(betas)
        self.rows.add({b: 1.0 for b in betas}, 1.0, np.inf)
        for (c, kk), b in zip(items, betas):
            M = self._big_m(self._lower(c))
            e = dict(expr)
            e[b] = e.get(b, 0.0) + M  # expr - M (1 - beta) <= r(c); expr's largest value stays rho_hi
            self._bound(c, kk, e, const - M)

    def _atom(self, node, k: int, expr: dict, const: float) -> None:
        """Rows that make ``expr + const <=`` the atom at sample k."""
        self._atom_rows(node, lambda d: [self.pos(d, k)], (id(node), "k", k), expr, const)

    def _atom_hull(self, node, seg: int, expr: dict, const: float) -> None:
        """Rows that make ``expr + const <=`` the atom on the whole of segment seg: each bound on
        every control point of the position's sub-interval polynomials (convex hull). A
        disjunction picks one face (or one axis and sign) for the whole segment."""
        self._atom_rows(node, lambda d: self.cps(d, seg), (id(node), seg), expr, const)

    def _atom_rows(self, node, points, key, expr: dict, const: float) -> None:
        """The atom's rows at every point ``points(drone)`` gives (each a position as three
        {column: weight}, one per axis); a disjunction's binaries are shared by all the points."""
        if node.op == "polytope":
            pts = points(node.drone)
            if node.inside:  # expr + const <= b_i - a_i . p  for every face
                for a, b in zip(node.A, node.b):
                    for p in pts:
                        self.rows.add(_plus(expr, p, a), -np.inf, b - const)
                return
            betas = self._betas(key, len(node.b))  # some face: expr + const <= a_i . p - b_i
            for a, b, bb in zip(node.A, node.b, betas):
                M = self._big_m(self._face_low(-a, -b))
                for p in pts:
                    e = _plus(expr, p, -a)
                    e[bb] = e.get(bb, 0.0) + M
                    self.rows.add(e, -np.inf, -b - const + M)
            return
        # separation, in the infinity norm: some axis and sign with expr + const <= s (p_i - p_j) - d
        Pi, Pj = points(node.i), points(node.j)
        betas = self._betas(key, 6)
        lo, hi = self.box
        for n, bb in enumerate(betas):
            axis, sgn = divmod(n, 2)
            sign = 1.0 if sgn == 0 else -1.0
            M = self._big_m(-(hi[axis] - lo[axis]) - node.d)
            for pi, pj in zip(Pi, Pj):
                e = dict(expr)
                for c, v in pi[axis].items():
                    e[c] = e.get(c, 0.0) - sign * v
                for c, v in pj[axis].items():
                    e[c] = e.get(c, 0.0) + sign * v
                e[bb] = e.get(bb, 0.0) + M
                self.rows.add(e, -np.inf, -node.d - const + M)

    def _betas(self, key, n: int) -> list[int]:
        """The n binaries of one disjunction, at least one of them 1 (made once per key and model)."""
        if key not in self._shared:
            betas = [self._binary(("atom", key, i)) for i in range(n)]
            self.rows.add({bb: 1.0 for bb in betas}, 1.0, np.inf)
            self._groups.append(betas)
            self._shared[key] = betas
        return self._shared[key]

    def cps(self, d: int, seg: int) -> list[list[dict]]:
        """The position's Bernstein control points on each sub-interval of segment seg, each as
        three {column: weight}, one per axis."""
        cols = segment_columns(seg, self.K)
        bases = [self.col(d, axis, 0, 0) for axis in range(3)]
        return [[{base + c: float(w) for c, w in zip(cols, row) if w != 0.0} for base in bases] for row in self.cp_W]

    # -- big M: the least that is sound -----------------------------------------------------
    def _big_m(self, lower: float) -> float:
        """M for ``expr - M (1 - beta) <= r`` with expr <= rho_hi and r >= lower (plus 1 m of slack)."""
        if self.cfg.big_m is not None:
            return float(self.cfg.big_m)
        return float(max(1.0, self.rho_hi - lower + 1.0))

    def _face_low(self, a: np.ndarray, b: float) -> float:
        """The least value of b - a . p over the workspace's bounding box."""
        lo, hi = self.box
        return float(b - np.sum(np.maximum(a * lo, a * hi)))

    def _lower(self, node) -> float:
        """A lower bound of r(node) at any time, for positions in the workspace's box."""
        return _LowerBound(self._face_low).visit(node)

    # -- lazy rows --------------------------------------------------------------------------
    def positions(self, x: np.ndarray) -> np.ndarray:
        P = np.zeros((self.D, self.N, 3))
        for d in range(self.D):
            for axis in range(3):
                base = self.col(d, axis, 0, 0)
                P[d, :, axis] = self.pmap @ x[base:base + 3 * self.K]
        return P

    def control_points(self, x: np.ndarray) -> np.ndarray:
        """(D, K-1, n_cp, 3): the control points of every segment's sub-interval polynomials."""
        out = np.zeros((self.D, self.K - 1, self.cp_W.shape[0], 3))
        for d in range(self.D):
            for axis in range(3):
                c = self.col(d, axis, 0, 0)
                blk = x[c:c + 3 * self.K]
                pp, vv, aa = blk[:self.K], blk[self.K:2 * self.K], blk[2 * self.K:]
                ends = np.stack([pp[:-1], vv[:-1], aa[:-1], pp[1:], vv[1:], aa[1:]], axis=1)  # (K-1, 6)
                out[d, :, :, axis] = ends @ self.cp_W.T
        return out

    def _hull_values(self, node, CP) -> np.ndarray:
        """Per segment, the atom's value on the hull, in the MILP's semantics (the least the rows allow)."""
        if node.op == "polytope":
            dist = node.b[None, None, :] - CP[node.drone] @ node.A.T  # (K-1, n_cp, faces)
            if node.inside:
                return dist.min(axis=(1, 2))
            return (-dist).min(axis=1).max(axis=1)
        diff = CP[node.i] - CP[node.j]  # (K-1, n_cp, 3)
        return np.maximum(diff.min(axis=1), (-diff).min(axis=1)).max(axis=1) - node.d

    def _lacking(self, x: np.ndarray, margin: float):
        CP, rho = self.control_points(x), float(x[self.rho])
        for key, node in self._atoms.items():
            vals = self._hull_values(node, CP)
            for seg in np.flatnonzero(vals < rho + margin):
                if (key, int(seg)) not in self.active:
                    yield key, int(seg)

    def violated_count(self, x) -> int:
        return sum(1 for _ in self._lacking(x, -1e-6))

    def add_violated(self, x: np.ndarray) -> int:
        """Activate every left-out (atom, segment) whose hull value comes within lazy_margin_m of rho; the count."""
        new = set()
        for key, seg in self._lacking(x, self.cfg.lazy_margin_m):
            for sg in range(seg - self.cfg.lazy_neighbours, seg + self.cfg.lazy_neighbours + 1):
                if 0 <= sg < self.K - 1 and (key, sg) not in self.active:
                    new.add((key, sg))
        self.active.update(new)
        return len(new)

    def trajectory(self, x: np.ndarray) -> Trajectory:
        kn = np.zeros((self.D, 3, 3, self.K))
        for d in range(self.D):
            for axis in range(3):
                for what in range(3):
                    c = self.col(d, axis, what, 0)
                    kn[d, axis, what] = x[c:c + self.K]
        t = np.linspace(0.0, self.scn.params.T, self.scn.params.n_steps)
        return Trajectory(t, *sample_chain(self.knot_t, kn, t))  # the same sampling of the same chain as stl


def _highs_lp(highspy, A: scipy.sparse.csc_matrix, cost, clo, chi, lo_r, hi_r, *, maximize: bool = False,
              integrality: list | None = None):
    """A HighsLp of ``lo_r <= A x <= hi_r``, ``clo <= x <= chi`` (inf for no bound) and the given cost."""
    inf = highspy.kHighsInf
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = int(A.shape[1]), int(A.shape[0])
    lp.col_cost_ = cost
    lp.col_lower_, lp.col_upper_ = np.where(np.isinf(clo), -inf, clo), np.where(np.isinf(chi), inf, chi)
    lp.row_lower_, lp.row_upper_ = np.where(np.isinf(lo_r), -inf, lo_r), np.where(np.isinf(hi_r), inf, hi_r)
    if maximize:
        lp.sense_ = highspy.ObjSense.kMaximize
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_, lp.a_matrix_.index_ = A.indptr.astype(np.int32), A.indices.astype(np.int32)
    lp.a_matrix_.value_ = A.data
    lp.a_matrix_.num_col_, lp.a_matrix_.num_row_ = int(A.shape[1]), int(A.shape[0])
    if integrality is not None:
        lp.integrality_ = integrality
    return lp


def _plus(expr: dict, P: list[dict], a: np.ndarray) -> dict:
    """expr + a . p as {column: weight}."""
    e = dict(expr)
    for axis in range(3):
        if a[axis] == 0.0:
            continue
        for c, v in P[axis].items():
            e[c] = e.get(c, 0.0) + a[axis] * v
    return e
