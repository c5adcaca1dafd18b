"""The STL planner of Silano et al. (eq. 3): maximise smooth robustness over jerk-optimal primitives.

Decision variables are knot states (position, velocity, acceleration per axis) every
``knot_dt`` seconds; between knots each axis follows the fixed-end jerk-optimal primitive, so
every sampled position is a linear function of two neighbouring knots. The mission's smooth
(LSE, Def. 2) robustness is evaluated on a grid of period ``eval_dt`` and encoded with one
auxiliary variable z per min/max block and the constraint

    min block:  sum_i exp(-c (x_i - z)) <= 1   (z <= LSE-min of the x_i)
    max block:  sum_i exp(+c (x_i - z)) >= 1   (z <= LSE-max of the x_i)

Robustness is monotone in every block, so at the optimum each z equals its block's smooth
value; the Hessian stays sparse because each constraint is a sum of terms that touch only one
segment. |v| <= v_max and |a| <= a_max hold on the whole trajectory, not only at knots: they
are imposed on the Bernstein coefficients of each segment's velocity (degree 4) and
acceleration (degree 3) polynomials, which bound the polynomial (convex-hull property), on
``hull_splits`` sub-intervals per segment. The problem couples all axes and drones (polytope
and separation predicates), so it is solved jointly, not per axis as eq. (3) suggests.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.sparse

from towerbench.dynamics import Primitive, sample_piecewise
from towerbench.methods.base import PlanResult, Status, Trajectory
from towerbench.methods.initial_guess import knot_guess
from towerbench.scenarios import Scenario
from towerbench.stl import CasadiSemantics
from towerbench.stl.formula import MAX, MIN

_IPOPT_STATUS = {
    "Solve_Succeeded": Status.SOLVED,
    "Solved_To_Acceptable_Level": Status.ACCEPTABLE,
    "Maximum_Iterations_Exceeded": Status.ITERATION_LIMIT,
    "Maximum_CpuTime_Exceeded": Status.TIMEOUT,
    "Maximum_WallTime_Exceeded": Status.TIMEOUT,
    "Infeasible_Problem_Detected": Status.INFEASIBLE,
}


def _segment_weights(h: float, taus: np.ndarray, what: str) -> np.ndarray:
    """Weights (len(taus), 6) of (p0, v0, a0, p1, v1, a1) giving ``what`` at times taus in a segment."""
    E = np.eye(6)
    prim = Primitive.between(E[0], E[1], E[2], h, E[3], E[4], E[5])
    W = prim.sample(np.asarray(taus, float)[:, None])[what]
    W[np.abs(W) < 1e-12] = 0.0  # round-off would make the sparse problem dense
    return W


def _bernstein_weights(h: float, degree: int, what: str, u0: float, u1: float) -> np.ndarray:
    """Weights (degree+1, 6) of the Bernstein coefficients of ``what`` on [u0 h, u1 h] of a segment."""
    s = np.linspace(0.0, 1.0, degree + 1)
    B = np.array([[math.comb(degree, i) * sj**i * (1 - sj) ** (degree - i) for i in range(degree + 1)] for sj in s])
    W = np.linalg.solve(B, _segment_weights(h, h * (u0 + s * (u1 - u0)), what))
    W[np.abs(W) < 1e-10] = 0.0
    return W


def _seg_cols(s: int, K: int) -> list[int]:
    """Columns of (p_s, v_s, a_s, p_s+1, v_s+1, a_s+1) in one drone-axis block [p(K), v(K), a(K)]."""
    return [s, K + s, 2 * K + s, s + 1, K + s + 1, 2 * K + s + 1]


def _sample_map(h: float, tau: np.ndarray, seg: np.ndarray, K: int, what: str) -> ca.DM:
    """Sparse (M, 3K) map from one drone-axis block of knots to ``what`` at the M samples."""
    W = _segment_weights(h, tau, what)
    rows, cols, vals = [], [], []
    for m in range(len(tau)):
        for q, col in enumerate(_seg_cols(int(seg[m]), K)):
            if W[m, q] != 0.0:
                rows.append(m), cols.append(col), vals.append(W[m, q])
    return _sparse_dm(rows, cols, vals, (len(tau), 3 * K))


def _per_segment(W: np.ndarray, K: int) -> ca.DM:
    """Sparse ((K-1) r, 3K) map applying the (r, 6) segment weights W to every segment of a drone-axis block."""
    rows, cols, vals = [], [], []
    for s in range(K - 1):
        for q, col in enumerate(_seg_cols(s, K)):
            for i in np.nonzero(W[:, q])[0]:
                rows.append(s * W.shape[0] + i), cols.append(col), vals.append(W[i, q])
    return _sparse_dm(rows, cols, vals, ((K - 1) * W.shape[0], 3 * K))


def _hull_weights(h: float, splits: int) -> tuple[np.ndarray, np.ndarray]:
    """Bernstein coefficients of v (degree 4) and a (degree 3) on ``splits`` sub-intervals of a segment.

    Returns the stacked (rows, 6) weights and each row's kind ("v" or "a"), for |v| <= v_max and
    |a| <= a_max on the whole segment (convex-hull property).
    """
    W, kinds = [], []
    u = np.linspace(0.0, 1.0, splits + 1)
    for u0, u1 in zip(u[:-1], u[1:]):
        for degree, what in ((4, "v"), (3, "a")):
            W.append(_bernstein_weights(h, degree, what, u0, u1))
            kinds += [what] * (degree + 1)
    return np.vstack(W), np.array(kinds)


def _jerk_weights(h: float) -> np.ndarray:
    """(3, 6) weights whose squared outputs sum to the integral of jerk^2 over a segment (3-point Gauss, exact)."""
    gx, gw = np.polynomial.legendre.leggauss(3)
    return _segment_weights(h, h * (gx + 1) / 2, "j") * np.sqrt(gw * h / 2)[:, None]


def _sparse_dm(rows, cols, vals, shape) -> ca.DM:
    """A CasADi sparse matrix from triplets (duplicates summed), via SciPy's CSC layout."""
    m = scipy.sparse.csc_matrix((vals, (rows, cols)), shape=shape)
    m.sum_duplicates()
    m.sort_indices()
    return ca.DM(ca.Sparsity(shape[0], shape[1], m.indptr.tolist(), m.indices.tolist()), m.data.tolist())


@dataclass
class STLPlanner:
    """CasADi + IPOPT planner maximising the mission's smooth robustness (eq. 3)."""

    name: str = "stl"
    knot_dt: float = 1.0
    eval_dt: float = 0.25
    c: float | None = None  # LSE scaling; None takes the scenario's (Table I: 5)
    hull_splits: int = 2
    min_encoding: str = "epigraph"  # "epigraph" (exact min) or "lse" (Def. 2 for mins too)
    fan_in: int = 16  # LSE blocks with more leaves become a tree of blocks (same value)
    energy_weight: float = 0.0  # eq. (4): weight of eps' eps with eps >= a^2 on the eval grid; 0 is eq. (3)
    reg_weight: float = 1e-4  # weight of the integral of jerk^2: among equally robust plans, the smoothest
    rest_at_end: bool = True
    cruise_mps: float = 1.5
    guess_margin_m: float = 1.0
    max_iter: int = 1000
    max_wall_time_s: float = 300.0
    tol: float = 1e-5
    print_level: int = 0
    linear_solver: str = "mumps"
    fallback: bool = True  # retry once from a slower initial route when IPOPT returns no plan
    mumps_pivot_order: int = 6  # QAMD: handles the quasi-dense rows; 4d8t solve 29 s against 45 s with AMD

    def __post_init__(self):
        for key in ("knot_dt", "eval_dt", "max_wall_time_s", "tol", "cruise_mps"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ValueError(f"method.{key} must be a finite number > 0 (got {v!r})")
        for key, lo in (("hull_splits", 1), ("fan_in", 2), ("max_iter", 1)):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, int) or v < lo:
                raise ValueError(f"method.{key} must be an integer >= {lo} (got {v!r})")
        for key in ("reg_weight", "energy_weight"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise ValueError(f"method.{key} must be a finite number >= 0 (got {v!r})")
        if self.c is not None and not (math.isfinite(self.c) and self.c > 0):
            raise ValueError(f"method.c must be > 0 or null (got {self.c})")
        if self.min_encoding not in ("epigraph", "lse"):
            raise ValueError(f"method.min_encoding must be 'epigraph' or 'lse' (got {self.min_encoding!r})")

    def validate(self, scenario: Scenario) -> None:
        """Raise ValueError if this configuration cannot plan ``scenario`` (grids, intervals)."""
        self._grid(scenario)
        scenario.mission.check(self.eval_dt, scenario.params.T)

    def plan(self, scenario: Scenario, *, seed: int = 0) -> PlanResult:
        """Solve; if IPOPT fails (infeasible, error), try once more from a slower, wider route.

        Iteration and time limits are the user's budget and are not retried. The seed is
        unused: the problem and the solver are deterministic.
        """
        first = self._solve(scenario, self)
        if not self.fallback or first.status not in (Status.INFEASIBLE, Status.ERROR, Status.INVALID_OUTPUT):
            return first
        slower = dataclasses.replace(self, cruise_mps=0.6 * self.cruise_mps, guess_margin_m=1.5 * self.guess_margin_m,
                                     fallback=False)
        second = self._solve(scenario, slower)
        info = dict(second.info, attempts=2, first_solver_status=first.solver_status)
        return dataclasses.replace(
            second, info=info,
            build_time_s=(first.build_time_s or 0.0) + (second.build_time_s or 0.0),
            solve_time_s=(first.solve_time_s or 0.0) + (second.solve_time_s or 0.0),
            message=f"first attempt: {first.solver_status}; retried from a slower initial route")

    @staticmethod
    def _solve(scenario: Scenario, cfg: "STLPlanner") -> PlanResult:
        t0 = time.perf_counter()
        prob = cfg._build(scenario)
        solver = ca.nlpsol("stl", "ipopt", prob["nlp"], cfg._ipopt_options())
        build_s = time.perf_counter() - t0  # building the problem and CasADi's derivatives
        t1 = time.perf_counter()
        sol = solver(x0=prob["x0"], lbx=prob["lbx"], ubx=prob["ubx"], lbg=prob["lbg"], ubg=prob["ubg"])
        solve_s = time.perf_counter() - t1
        stats = solver.stats()
        raw = str(stats.get("return_status", "unknown"))
        status = _IPOPT_STATUS.get(raw, Status.ERROR)
        iters = int(stats.get("iter_count", -1))
        x = np.asarray(sol["x"]).ravel()
        info = {"n_variables": int(x.size), "n_constraints": int(prob["lbg"].size), "n_aux": prob["n_aux"],
                "c": prob["c"], "objective_smooth": -float(sol["f"]), "attempts": 1}
        if not np.all(np.isfinite(x)):
            return PlanResult(Status.INVALID_OUTPUT, None, raw, iters, solve_s, build_s,
                              "solver returned NaN or inf", info)
        traj = cfg.trajectory(scenario, prob["knot_t"], prob["unpack"](x))
        if not traj.is_finite():
            return PlanResult(Status.INVALID_OUTPUT, None, raw, iters, solve_s, build_s,
                              "trajectory has NaN or inf", info)
        return PlanResult(status, traj, raw, iters, solve_s, build_s, "", info)

    # ---------------------------------------------------------------------------------------
    def _ipopt_options(self) -> dict:
        return {
            "print_time": False,
            "ipopt.print_level": self.print_level,
            "ipopt.sb": "yes",
            "ipopt.max_iter": self.max_iter,
            "ipopt.max_wall_time": self.max_wall_time_s,
            "ipopt.tol": self.tol,
            "ipopt.linear_solver": self.linear_solver,
            **({"ipopt.mumps_pivot_order": self.mumps_pivot_order} if self.linear_solver == "mumps" else {}),
            "ipopt.mu_strategy": "adaptive",
        }

    def _grid(self, scn: Scenario):
        p = scn.params
        for key, dt in (("knot_dt", self.knot_dt), ("eval_dt", self.eval_dt)):
            n = p.T / dt
            if not (dt > 0 and abs(n - round(n)) < 1e-6):
                raise ValueError(f"method.{key} must divide the horizon T = {p.T} (got {dt})")
        r = self.knot_dt / self.eval_dt
        if abs(r - round(r)) > 1e-6:
            raise ValueError(f"method.knot_dt must be a multiple of eval_dt (got {self.knot_dt}, {self.eval_dt})")
        K = int(round(p.T / self.knot_dt)) + 1
        M = int(round(p.T / self.eval_dt)) + 1
        return np.linspace(0.0, p.T, K), np.linspace(0.0, p.T, M)

    def _build(self, scn: Scenario) -> dict:
        p = scn.params
        c = float(self.c if self.c is not None else p.c)
        knot_t, eval_t = self._grid(scn)
        scn.mission.check(self.eval_dt, p.T)
        K, M, D, h = knot_t.size, eval_t.size, scn.n_drones, self.knot_dt
        nseg = 3 * K  # variables per drone and axis: p[0..K), v[0..K), a[0..K)

        # positions on the eval grid: linear in the knots of each sample's segment
        seg = np.minimum((eval_t / h + 1e-9).astype(int), K - 2)
        tau = eval_t - knot_t[seg]
        Wp = _sample_map(h, tau, seg, K, "p")

        # Bernstein hull rows for |v| and |a| on every segment and sub-interval
        Wh, kinds = _hull_weights(h, self.hull_splits)
        Hm = _per_segment(Wh, K)
        hull_bound = np.tile(np.where(kinds == "v", p.v_max, p.a_max), K - 1)

        x = ca.SX.sym("x", D * 3 * nseg)
        # Positions on the eval grid are variables of their own, tied to the knots by linear
        # equalities: every nonlinear block then touches only a few variables, which keeps the
        # Hessian nearly block-diagonal and building its derivatives cheap.
        qs = ca.SX.sym("q", D * 3 * M)
        positions = [ca.reshape(qs[d * 3 * M:(d + 1) * 3 * M], M, 3).T for d in range(D)]
        g_pos = [qs[(d * 3 + j) * M:(d * 3 + j + 1) * M] - ca.mtimes(Wp, x[(d * 3 + j) * nseg:(d * 3 + j + 1) * nseg])
                 for d in range(D) for j in range(3)]

        # initial guess and the aux variables' starting values (same traversal, numeric)
        guess = knot_guess(scn, knot_t, cruise_mps=self.cruise_mps, margin_m=self.guess_margin_m)
        x0 = guess.reshape(-1).copy()  # (D, 3 axes, 3 comps, K) flattens to the variable layout
        guess_pos = np.stack([sample_piecewise(knot_t, guess[d, :, 0], guess[d, :, 1], guess[d, :, 2], eval_t)["p"].T
                              for d in range(D)])
        epigraph = self.min_encoding == "epigraph"
        z0: list[float] = []

        def tree(make):
            """Split LSE blocks with more than ``fan_in`` leaves into a tree of smaller ones.

            LSE is associative (LSE(x, y, w) = LSE(LSE(x, y), w)), so the value is unchanged,
            while each constraint row stays short: fewer colours for the Jacobian and Hessian.
            """
            def block(kind, leaves):
                n = int(np.size(leaves)) if isinstance(leaves, np.ndarray) else int(leaves.numel())
                if (kind == MIN and epigraph) or n <= self.fan_in:
                    return make(kind, leaves)
                parts = [block(kind, leaves[i:min(i + self.fan_in, n)]) for i in range(0, n, self.fan_in)]
                stacked = np.array(parts, float) if isinstance(leaves, np.ndarray) else ca.vertcat(*parts)
                return block(kind, stacked)
            return block

        def numeric_block(kind, y):
            sgn = 1.0 if kind == MAX else -1.0
            if kind == MIN and epigraph:
                val = float(y.min())
            else:
                m = (sgn * c * y).max()
                val = sgn * (m + np.log(np.exp(sgn * c * y - m).sum())) / c
            z0.append(val - 1e-3)
            return val

        CasadiSemantics(guess_pos, self.eval_dt, c, block=tree(numeric_block),
                        share_nested_min=epigraph).value(scn.mission, 0)

        zs, gz, lbz, ubz = [], [], [], []

        def symbolic_block(kind, leaves):
            z = ca.SX.sym(f"z{len(zs)}")
            zs.append(z)
            y = leaves - z
            n = int(leaves.numel())
            if kind == MIN and epigraph:
                # z <= every leaf: the exact min, one sparse (mostly linear) row per leaf
                gz.append(y)
                lbz.extend([0.0] * n)
                ubz.extend([np.inf] * n)
            else:
                # max: log sum exp(c y) >= 0; LSE min: log sum exp(-c y) <= 0. The log form's
                # gradient does not vanish when z overshoots every leaf (a plain sum of exps
                # does, and IPOPT then stalls at a point of local infeasibility). No max-shift
                # here: it doubles the cost of building the Hessian, and exp(c y) only overflows
                # for y > 700 / c, far outside the box bounds on z; IPOPT backtracks from a
                # trial point whose value is not finite. The Hessian is dense only over the
                # block's <= fan_in leaves.
                e = (c if kind == MAX else -c) * y
                gz.append(ca.log(ca.sum1(ca.exp(e))))
                lbz.append(0.0 if kind == MAX else -np.inf)
                ubz.append(np.inf if kind == MAX else 0.0)
            return z

        rho = CasadiSemantics(positions, self.eval_dt, c, block=tree(symbolic_block),
                              share_nested_min=epigraph).value(scn.mission, 0)
        assert len(zs) == len(z0), "numeric and symbolic traversals disagree"

        g_hull = [ca.mtimes(Hm, x[(d * 3 + j) * nseg:(d * 3 + j + 1) * nseg]) for d in range(D) for j in range(3)]
        # smoothness regulariser: the primitive's own cost, integral of jerk^2, exact by 3-point Gauss
        Jm = _per_segment(_jerk_weights(h), K)
        reg = self.reg_weight * sum(ca.sumsqr(ca.mtimes(Jm, x[(d * 3 + j) * nseg:(d * 3 + j + 1) * nseg]))
                                    for d in range(D) for j in range(3))
        # energy-aware variant (eq. 4): slacks eps >= a_k^2 on the eval grid, per drone and axis,
        # penalised by eps' Q eps with Q = energy_weight * eval_dt * I (positive semi-definite).
        # On the eval grid, not only at knots: with knots alone the optimizer zeroes a at the
        # knots and lets it swing in between.
        if self.energy_weight > 0:
            Wa = _sample_map(h, tau, seg, K, "a")
            acc = ca.vertcat(*[ca.mtimes(Wa, x[(d * 3 + j) * nseg:(d * 3 + j + 1) * nseg])
                               for d in range(D) for j in range(3)])
            eps = ca.SX.sym("eps", acc.numel())
            energy = self.energy_weight * self.eval_dt * ca.sumsqr(eps)
            g_energy, lbe, ube = [acc**2 - eps], np.full(acc.numel(), -np.inf), np.zeros(acc.numel())
        else:
            eps, energy, g_energy, lbe, ube = ca.SX(0, 1), 0.0, [], np.zeros(0), np.zeros(0)
        w = ca.vertcat(x, qs, *zs, eps)
        g = ca.vertcat(*g_pos, *g_hull, *gz, *g_energy)
        lbg = np.concatenate([np.zeros(D * 3 * M), np.tile(-hull_bound, 3 * D), lbz, lbe])
        ubg = np.concatenate([np.zeros(D * 3 * M), np.tile(hull_bound, 3 * D), ubz, ube])

        lbx = np.full(x.numel(), -np.inf)
        ubx = np.full(x.numel(), np.inf)
        starts = scn.starts
        for d in range(D):
            for j in range(3):
                off = (d * 3 + j) * nseg
                fix = {off: starts[d, j], off + K: 0.0, off + 2 * K: 0.0}
                if self.rest_at_end:
                    fix.update({off + 2 * K - 1: 0.0, off + 3 * K - 1: 0.0})
                for i, v in fix.items():
                    lbx[i] = ubx[i] = v
                    x0[i] = v
        # every block value is a robustness in metres: bounded by the workspace's size
        zb = float(np.ptp(scn.workspace.vertices, axis=0).max()) * 2.0
        q0 = guess_pos.transpose(0, 2, 1).reshape(-1)  # (D, 3, M): the layout of q
        if self.energy_weight > 0:
            acc0 = np.stack([sample_piecewise(knot_t, guess[d, :, 0], guess[d, :, 1], guess[d, :, 2], eval_t)["a"]
                             for d in range(D)])  # (D, 3, M): the layout of acc
            eps0 = acc0.reshape(-1) ** 2 + 1e-3
        else:
            eps0 = np.zeros(0)
        lbw = np.concatenate([lbx, np.full(qs.numel(), -np.inf), np.full(len(zs), -zb), np.zeros(eps.numel())])
        ubw = np.concatenate([ubx, np.full(qs.numel(), np.inf), np.full(len(zs), zb), np.full(eps.numel(), np.inf)])
        w0 = np.concatenate([x0, q0, z0, eps0])

        def unpack(wv):
            return wv[: x.numel()].reshape(D, 3, 3, K)

        return {"nlp": {"x": w, "f": -rho + reg + energy, "g": g}, "x0": w0, "lbx": lbw, "ubx": ubw,
                "lbg": lbg, "ubg": ubg, "knot_t": knot_t, "unpack": unpack, "n_aux": len(zs), "c": c}

    def trajectory(self, scn: Scenario, knot_t: np.ndarray, knots: np.ndarray) -> Trajectory:
        """Sample the knot chain (n_drones, 3, 3, K) on the scenario's Ts grid."""
        t = np.linspace(0.0, scn.params.T, scn.params.n_steps)
        s = [sample_piecewise(knot_t, knots[d, :, 0], knots[d, :, 1], knots[d, :, 2], t) for d in range(knots.shape[0])]
        return Trajectory(t, *(np.stack([si[k].T for si in s]) for k in ("p", "v", "a")))
