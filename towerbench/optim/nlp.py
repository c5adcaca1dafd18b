"""A small NLP builder over CasADi MX: named variable blocks, constraint blocks and cost terms, one IPOPT solver.

Pieces of a problem (kinematics, mission, bounds, regulariser, energy) each add what they need
through ``add_vars``, ``add_constraints`` and ``add_cost``; ``solver`` assembles them into one
``nlpsol``. Creating an nlpsol generates the derivatives (gradient, Jacobian, Hessian of the
Lagrangian), which is most of the build time, so solvers are cached by the problem's content:

* key: SHA-256 of CasADi's serialisation of the function (w[, p]) -> (f, g), which holds every
  expression, constant and sparsity pattern, plus the solver options and the casadi version.
  Two problems with one key are the same function, so a cached solver cannot give the plan of
  another problem; any change to a piece, a bound-free constant or an option is a new key.
  Bounds and start values are not part of the function (they are passed at each call).
* where: in memory (per process, up to ``MEMORY_SLOTS`` solvers), and on disk only when the
  environment names a directory, ``TOWERBENCH_NLP_CACHE=DIR`` (``on`` means
  ``~/.cache/towerbench/nlp``): one ``<key>.casadi`` file per solver, written atomically
  (temporary file, then rename); a file that does not load is deleted and rebuilt. The disk
  is off by default: a saved solver is 1 to 10 MB and, with the mission's rows as sparse MX
  products, loads about as fast as it builds (2d4t: 0.12 s to load, 0.08 to 0.45 s to build).

A solver asked for ``iterations=True`` calls IPOPT's iteration callback (``Iterations``) at every
iteration, which passes the iterate to whatever ``listening(fn)`` has set (the planner's anytime
data). Such a solver holds a Python object, so it has a key of its own and stays in memory only.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

MEMORY_SLOTS = 32
_MEMORY: "OrderedDict[str, tuple]" = OrderedDict()  # key -> (solver, its iteration callback or None)
_LISTENER = None  # fn(x, g) called by every Iterations callback, or None


class listening:
    """``with listening(fn): solver(...)``: ``fn(x, g)`` at each IPOPT iteration of a solver built with ``iterations=True``.

    ``x`` and ``g`` are numpy copies of the iterate and its constraint values. What ``fn`` raises
    is dropped (the solve goes on): the callback is a window on the solve, never a part of it.
    """

    def __init__(self, fn):
        self.fn = fn

    def __enter__(self):
        global _LISTENER
        self.saved, _LISTENER = _LISTENER, self.fn
        return self

    def __exit__(self, *exc):
        global _LISTENER
        _LISTENER = self.saved


class Iterations(ca.Callback):
    """IPOPT's ``iteration_callback``: hands each iterate (x, g) to the current ``listening`` function."""

    def __init__(self, nx: int, ng: int, np_: int):
        ca.Callback.__init__(self)
        self.sizes = {"x": nx, "lam_x": nx, "g": ng, "lam_g": ng, "p": np_, "lam_p": np_, "f": 1}
        names = [ca.nlpsol_out(i) for i in range(ca.nlpsol_n_out())]
        self.ix, self.ig = names.index("x"), names.index("g")
        self.construct("iterations", {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        n = self.sizes.get(ca.nlpsol_out(i), 0)
        return ca.Sparsity.dense(n, 1) if n else ca.Sparsity(0, 0)

    def eval(self, arg):
        fn = _LISTENER
        if fn is not None:
            try:
                fn(np.asarray(arg[self.ix]).ravel(), np.asarray(arg[self.ig]).ravel())
            except Exception:  # noqa: BLE001 - a listener's bug must not stop the solve
                pass
        return [0]


def cache_dir() -> Path | None:
    """The on-disk solver cache named by ``TOWERBENCH_NLP_CACHE``, or None (unset, empty or ``off``)."""
    v = os.environ.get("TOWERBENCH_NLP_CACHE", "").strip()
    if v.lower() in ("", "off", "0", "no", "false"):
        return None
    if v.lower() in ("on", "1", "yes", "true"):
        return Path.home() / ".cache" / "towerbench" / "nlp"
    return Path(v).expanduser()


@dataclass
class _Block:
    name: str
    sym: ca.MX
    lb: np.ndarray
    ub: np.ndarray
    x0: np.ndarray
    keys: list = field(default_factory=list)


@dataclass
class NLPBuilder:
    """Collects variables, parameters, constraints and costs; ``solver()`` makes (or reuses) the IPOPT solver.

    ``sym``: the CasADi symbol type, MX (default: a few big sparse products, cheap to derive) or
    SX (small problems solved many times, such as the replanner's, evaluate faster as SX).
    """

    vars: list = field(default_factory=list)
    cons: list = field(default_factory=list)
    costs: list = field(default_factory=list)
    params: list = field(default_factory=list)
    sym: type = ca.MX

    def add_vars(self, name: str, n: int, lb=-np.inf, ub=np.inf, x0=0.0):
        sym = self.sym.sym(name, int(n))
        self.vars.append(_Block(name, sym, *(np.broadcast_to(np.asarray(v, float), (int(n),)).copy()
                                             for v in (lb, ub, x0))))
        return sym

    def add_params(self, name: str, n: int):
        """Symbols whose values are given at each solve (``p``), for example other drones' positions."""
        sym = self.sym.sym(name, int(n))
        self.params.append((name, sym))
        return sym

    def add_constraints(self, name: str, g, lb, ub, keys=None) -> None:
        """Rows lb <= g <= ub; ``keys`` (one per row, default their index) name them for warm starts."""
        g = ca.vertcat(g) if not isinstance(g, (ca.SX, ca.MX)) else g
        n = int(g.numel())
        self.cons.append(_Block(name, ca.vec(g), *(np.broadcast_to(np.asarray(v, float), (n,)).copy()
                                                   for v in (lb, ub)), np.zeros(n)))
        self.cons[-1].keys = [(name, k) for k in (keys if keys is not None else range(n))]

    def add_cost(self, name: str, f) -> None:
        self.costs.append((name, f))

    # assembled views --------------------------------------------------------------------------
    def var(self, name: str) -> _Block:
        return next(b for b in self.vars if b.name == name)

    def offsets(self) -> dict[str, slice]:
        out, o = {}, 0
        for b in self.vars:
            out[b.name] = slice(o, o + b.sym.numel())
            o += b.sym.numel()
        return out

    def constraint_sizes(self) -> dict[str, int]:
        sizes: dict[str, int] = {}
        for b in self.cons:
            sizes[b.name] = sizes.get(b.name, 0) + int(b.sym.numel())
        return sizes

    def bounds(self) -> dict[str, np.ndarray]:
        cat = np.concatenate
        return {"x0": cat([b.x0 for b in self.vars]), "lbx": cat([b.lb for b in self.vars]),
                "ubx": cat([b.ub for b in self.vars]),
                "lbg": cat([b.lb for b in self.cons]) if self.cons else np.zeros(0),
                "ubg": cat([b.ub for b in self.cons]) if self.cons else np.zeros(0)}

    def row_keys(self) -> list:
        return [k for b in self.cons for k in b.keys]

    def problem(self) -> dict:
        f = sum((c for _, c in self.costs), self.sym(0))
        g = ca.vertcat(*[b.sym for b in self.cons]) if self.cons else self.sym(0, 1)
        out = {"x": ca.vertcat(*[b.sym for b in self.vars]), "f": f, "g": g}
        if self.params:
            out["p"] = ca.vertcat(*[s for _, s in self.params])
        return out

    def solver(self, options: dict, iterations: bool = False) -> tuple[ca.Function, bool]:
        """The IPOPT solver of this problem with ``options``, and whether it came from the cache.

        ``iterations``: the solver calls ``Iterations`` at every iteration (see ``listening``)."""
        return cached_nlpsol(self.problem(), options, iterations)


def problem_key(nlp: dict, options: dict) -> str:
    ins = [nlp["x"]] + ([nlp["p"]] if "p" in nlp else [])
    fn = ca.Function("nlp_key", ins, [nlp["f"], nlp["g"]])
    h = hashlib.sha256(fn.serialize().encode())
    h.update(repr(sorted(options.items())).encode())
    h.update(ca.__version__.encode())
    return h.hexdigest()[:32]


def cached_nlpsol(nlp: dict, options: dict, iterations: bool = False) -> tuple[ca.Function, bool]:
    """``ca.nlpsol(..., "ipopt", nlp, options)``, reused from memory or disk when the same problem was built before.

    ``iterations``: with IPOPT's iteration callback (``Iterations``); never saved to disk."""
    key = problem_key(nlp, options) + ("-iterations" if iterations else "")
    if key in _MEMORY:
        _MEMORY.move_to_end(key)
        return _MEMORY[key][0], True
    if iterations:
        cb = Iterations(int(nlp["x"].numel()), int(nlp["g"].numel()), int(nlp["p"].numel()) if "p" in nlp else 0)
        solver = ca.nlpsol("stl", "ipopt", nlp, {**options, "iteration_callback": cb})
        _remember(key, solver, cb)
        return solver, False
    folder = cache_dir()
    path = folder / f"{key}.casadi" if folder else None
    solver = None
    if path is not None and path.is_file():
        try:
            solver = ca.Function.load(str(path))
        except Exception:  # a damaged or foreign file: rebuild it
            path.unlink(missing_ok=True)
            solver = None
    hit = solver is not None
    if solver is None:
        solver = ca.nlpsol("stl", "ipopt", nlp, options)
        if path is not None:
            tmp = None
            try:
                folder.mkdir(parents=True, exist_ok=True)
                fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
                os.close(fd)
                solver.save(tmp)
                os.replace(tmp, path)
            except Exception:  # a read-only or full disk, or a solver CasADi cannot save: the cache is optional
                if tmp is not None:
                    Path(tmp).unlink(missing_ok=True)
    _remember(key, solver, None)
    return solver, hit


def _remember(key: str, solver: ca.Function, callback) -> None:
    _MEMORY[key] = (solver, callback)  # the callback lives as long as the solver that calls it
    while len(_MEMORY) > MEMORY_SLOTS:
        _MEMORY.popitem(last=False)
