"""The optimizer's encoding of a mission: blocks of leaves, evaluated numerically and symbolically from one traversal.

A formula's smooth robustness (Def. 2) on a grid of period ``Ts`` is a tree of min and max
*blocks*. The optimizer gives each block one variable z and constraints that make z a lower
bound of the block's value, so maximising the root's z maximises the robustness:

    epigraph min:  z <= x_i for every leaf x_i          (the exact min, one row per leaf)
    LSE min:       log sum_i exp(-c (x_i - z)) <= 0      (z <= LSE-min, Def. 2)
    LSE max:       log sum_i exp(+c (x_i - z)) >= 0      (z <= LSE-max, Def. 2)

Leaves come in vectorised chunks: face distances of a drone to a polytope at a set of samples,
drone-pair distances, keep-outs (the LSE-max over an obstacle's faces, folded into the min
block that uses it, so that it costs one row and no variable), and other blocks' z. The
traversal runs once and records the structure; ``values`` evaluates it on numeric positions
(the start values of every z, and the exact check of every row), ``rows`` builds CasADi rows
for a chosen subset of it. Every block is monotone in its leaves, which holds because
negations are pushed down to the predicates first (negation normal form).

Rows of a large epigraph block that cannot be active need not be in the problem: the block
marks its rows ``lazy`` and the planner chooses which to include (``towerbench.methods.stl_planner``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import scipy.sparse

from towerbench.dynamics.knots import to_dm
from towerbench.stl.visitor import Visitor
from towerbench.stl.formula import (MAX, MIN, Always, And, Eventually, Formula, Not, Or, Polytope, Until)


class EncodingError(ValueError):
    """A formula the optimizer's encoding cannot express; the message names the sub-formula."""


def nnf(node: Formula, negate: bool = False) -> Formula:
    """The formula with every negation pushed down to a predicate (negation normal form).

    !G phi = F !phi, !F phi = G !phi, !(a & b) = !a | !b, !in = out; a negated separation stays
    a negated atom. A negated until has no dual here (release) and is rejected.
    """
    return _NNF().visit(node, negate)


class _NNF(Visitor):
    """Negation normal form: ``visit(node, negate)`` is ``node`` (or its negation) with negations at the atoms."""

    def unhandled(self, node, negate):
        raise EncodingError(f"no optimizer encoding for {type(node).__name__}: {node}")

    def _named(self, out: Formula, node: Formula, negate: bool) -> Formula:
        out.name = node.name if not negate else None
        return out

    def visit_not(self, node, negate):
        return nnf(node.phi, not negate)

    def visit_polytope(self, node, negate):
        return Polytope(node.region, node.A, node.b, node.drone, inside=not node.inside) if negate else node

    def visit_separation(self, node, negate):
        return Not(node) if negate else node

    def visit_and(self, node, negate):
        return self._named((Or if negate else And)(*[nnf(p, negate) for p in node.phis]), node, negate)

    def visit_or(self, node, negate):
        return self._named((And if negate else Or)(*[nnf(p, negate) for p in node.phis]), node, negate)

    def visit_always(self, node, negate):
        return self._named((Eventually if negate else Always)(nnf(node.phi, negate), node.a, node.b), node, negate)

    def visit_eventually(self, node, negate):
        return self._named((Always if negate else Eventually)(nnf(node.phi, negate), node.a, node.b), node, negate)

    def visit_until(self, node, negate):
        if negate:
            raise EncodingError(f"the optimizer cannot encode a negated until: !{node}")
        return self._named(Until(nnf(node.phi), nnf(node.psi), node.a, node.b), node, negate)


# ---------------------------------------------------------------------------------------------
# leaf chunks: each knows its numeric values (on positions P (D, M, 3) and block values z) and its
# affine forms in the positions, block values and pair distances (``Affine``)


@dataclass
class Faces:
    """sign * (b_i - a_i . p_drone(k)) for every face i and sample k: values ordered (face, sample)."""

    drone: int
    A: np.ndarray
    b: np.ndarray
    sign: float
    ks: list = field(default_factory=list)

    def key(self):
        return ("faces", self.drone, id(self.A), self.sign)

    def size(self) -> int:
        return self.b.size * len(self.ks)

    def values(self, P, z):
        return (self.sign * (self.b[:, None] - self.A @ P[self.drone][self.ks].T)).ravel()

    def affine(self, asm: "Affine", sel=None):
        """(row of each term, column, value, constant of each element) for the selected elements."""
        n = len(self.ks)
        idx = np.arange(self.size()) if sel is None else np.asarray(sel, int)
        f, k = idx // n, np.asarray(self.ks)[idx % n]
        cols = np.stack([asm.p_col(self.drone, j, k) for j in range(3)], axis=1)  # (e, 3)
        vals = -self.sign * self.A[f]
        rows = np.repeat(np.arange(idx.size), 3)
        return rows, cols.ravel(), vals.ravel(), self.sign * self.b[f]


@dataclass
class KeepOut:
    """LSE-max over the faces of (a_i . p - b_i): the smooth value of ``out(polytope)``, one per sample."""

    drone: int
    A: np.ndarray
    b: np.ndarray
    c: float
    ks: list = field(default_factory=list)

    def key(self):
        return ("keepout", self.drone, id(self.A))

    def size(self) -> int:
        return len(self.ks)

    def values(self, P, z, exact: bool = False):
        e = P[self.drone][self.ks] @ self.A.T - self.b[None, :]
        if exact:
            return e.max(axis=1)
        e = self.c * e
        m = e.max(axis=1)
        return (m + np.log(np.exp(e - m[:, None]).sum(axis=1))) / self.c

    def witness_faces(self, P) -> np.ndarray:
        """Per sample, the face the drone is farthest outside of: the exact keep-out's witness."""
        return np.argmax(P[self.drone][self.ks] @ self.A.T - self.b[None, :], axis=1)

    def terms(self, asm: "Affine", sel, z_col: int):
        """LSE terms c (a_f . p - b_f - z) of each selected sample: (term rows (e, m), cols, vals, consts (e, m))."""
        sel = np.asarray(sel, int)
        m, e = self.b.size, sel.size
        k = np.asarray(self.ks)[sel]
        pc = np.stack([asm.p_col(self.drone, j, k) for j in range(3)], axis=1)  # (e, 3)
        rows = np.arange(e * m).reshape(e, m)  # term (sample, face)
        cols = np.concatenate([np.repeat(pc, m, axis=0), np.full((e * m, 1), z_col)], axis=1)
        vals = np.concatenate([np.tile(self.c * self.A, (e, 1)), np.full((e * m, 1), -self.c)], axis=1)
        return np.repeat(rows.ravel(), 4), cols.ravel(), vals.ravel(), np.tile(-self.c * self.b, e)

    def witness_affine(self, asm: "Affine", sel, faces):
        """a_f . p - b_f for the selected samples, f each sample's witness face (exact and linear)."""
        sel = np.asarray(sel, int)
        f, k = faces[sel], np.asarray(self.ks)[sel]
        cols = np.stack([asm.p_col(self.drone, j, k) for j in range(3)], axis=1)
        return np.repeat(np.arange(sel.size), 3), cols.ravel(), self.A[f].ravel(), -self.b[f]


@dataclass
class Pairs:
    """sign * (||p_i(k) - p_j(k)|| - d) for every sample k."""

    i: int
    j: int
    d: float
    sign: float
    ks: list = field(default_factory=list)

    def key(self):
        return ("pairs", self.i, self.j, self.d, self.sign)

    def size(self) -> int:
        return len(self.ks)

    def values(self, P, z):
        return self.sign * (np.linalg.norm(P[self.i][self.ks] - P[self.j][self.ks], axis=1) - self.d)

    def affine(self, asm: "Affine", sel=None):
        idx = np.arange(self.size()) if sel is None else np.asarray(sel, int)
        cols = np.array([asm.pair_col(self.i, self.j, self.ks[e]) for e in idx], int)
        return np.arange(idx.size), cols, np.full(idx.size, self.sign), np.full(idx.size, -self.sign * self.d)


@dataclass
class Blocks:
    """The values z of other blocks."""

    ids: list = field(default_factory=list)

    def key(self):
        return ("blocks",)

    def size(self) -> int:
        return len(self.ids)

    def values(self, P, z):
        return z[self.ids]

    def affine(self, asm: "Affine", sel=None):
        ids = np.asarray(self.ids, int) if sel is None else np.asarray(self.ids, int)[np.asarray(sel, int)]
        return np.arange(ids.size), asm.z_col(ids), np.ones(ids.size), np.zeros(ids.size)


@dataclass
class Block:
    """One min or max block: z <= its smooth value over its leaf chunks."""

    kind: str  # MIN or MAX
    epigraph: bool  # exact min with one row per leaf (MIN only)
    chunks: list
    lazy: bool = False  # rows may be left out of a solve while they cannot be active

    def size(self) -> int:
        return sum(ch.size() for ch in self.chunks)

    def leaf_values(self, P, z, exact: bool = False) -> list:
        return [ch.values(P, z, exact) if isinstance(ch, KeepOut) else ch.values(P, z) for ch in self.chunks]

    def locate(self, i: int) -> tuple[int, int]:
        """(chunk, element within it) of the block's leaf i, leaves counted chunk by chunk."""
        for ci, ch in enumerate(self.chunks):
            if i < ch.size():
                return ci, i
            i -= ch.size()
        raise IndexError(f"leaf {i} past the block's {self.size()} leaves")


class MissionEncoding(Visitor):
    """The blocks of a mission at t = 0 on a grid of ``n_steps`` samples ``Ts`` apart.

    ``blocks[-1]`` is the root; blocks are listed children first, so one pass in order evaluates
    them. ``fan_in``: an LSE block with more leaves becomes a tree of blocks (LSE is
    associative, so the value is unchanged) that keeps each row short. ``lazy_min_leaves``:
    epigraph blocks with at least this many leaves mark their rows lazy.
    """

    def __init__(self, formula: Formula, Ts: float, n_steps: int, c: float, *, epigraph: bool = True,
                 fan_in: int = 16, lazy_min_leaves: int = 64):
        if not c > 0:
            raise ValueError(f"LSE scaling c must be > 0 (got {c})")
        self.Ts, self.n_steps, self.c = float(Ts), int(n_steps), float(c)
        self.epigraph, self.fan_in, self.lazy_min_leaves = epigraph, int(fan_in), int(lazy_min_leaves)
        self.blocks: list[Block] = []
        self._values: dict = {}
        self.formula = nnf(formula)
        root = self._reduce(self.formula.kind or MIN, self._terms(self.formula, self.formula.kind or MIN, 0, True),
                            force=True)
        if not isinstance(root, Blocks):
            raise EncodingError(f"the mission has a constant robustness ({root}): nothing to optimise")
        self.root = len(self.blocks) - 1

    # evaluation ---------------------------------------------------------------------------------
    def values(self, P: np.ndarray, exact: bool = False) -> np.ndarray:
        """Every block's value on positions P (D, M, 3): smooth (exact min for epigraph blocks), or exact."""
        z = np.empty(len(self.blocks))
        for n, blk in enumerate(self.blocks):
            x = np.concatenate(blk.leaf_values(P, z, exact))
            if blk.kind == MIN and (blk.epigraph or exact):
                z[n] = x.min()
            elif exact:
                z[n] = x.max()
            else:
                s = 1.0 if blk.kind == MAX else -1.0
                y = s * self.c * x
                m = y.max()
                z[n] = s * (m + np.log(np.exp(y - m).sum())) / self.c
        return z

    def witnesses(self, P: np.ndarray) -> dict:
        """What attains each exact max on P: the leaf of every max block (the witness time of an F, the
        branch of an or), keyed by block; the face of every keep-out sample, keyed by (block, chunk)."""
        z = self.values(P, exact=True)
        out: dict = {}
        for n, blk in enumerate(self.blocks):
            if blk.kind == MAX:
                out[n] = int(np.argmax(np.concatenate(blk.leaf_values(P, z, True))))
            for ci, ch in enumerate(blk.chunks):
                if isinstance(ch, KeepOut):
                    out[(n, ci)] = ch.witness_faces(P)
        return out

    def emit(self, n: int, asm: "Affine", select=None, witness: dict | None = None) -> None:
        """Add block n's rows to ``asm``.

        ``select``: per chunk, the lazy rows kept. ``witness`` (from ``witnesses``): the exact
        encoding given the choices of leaf: a max block is z <= its witness leaf instead of the LSE
        over all of them, a keep-out is z <= the distance beyond its witness face, min blocks are
        exact mins.
        """
        blk, zc = self.blocks[n], asm.z_col(n)
        if blk.kind == MAX and witness is not None:
            ci, e = blk.locate(witness[n])
            asm.linear(*blk.chunks[ci].affine(asm, [e]), z_col=zc, keys=[(n, "w")])
            return
        if blk.kind == MIN and (blk.epigraph or witness is not None):
            for ci, ch in enumerate(blk.chunks):
                sel = None if select is None else select[ci]
                if sel is not None and len(sel) == 0:
                    continue
                if isinstance(ch, KeepOut):
                    idx = np.arange(ch.size()) if sel is None else sel
                    keys = [(n, ci, int(e)) for e in idx]
                    if witness is None:
                        asm.lse(ch.b.size, *ch.terms(asm, idx, zc), upper=False, keys=keys)
                    else:
                        asm.linear(*ch.witness_affine(asm, idx, witness[(n, ci)]), z_col=zc, keys=keys)
                else:
                    idx = range(ch.size()) if sel is None else sel
                    asm.linear(*ch.affine(asm, sel), z_col=zc, keys=[(n, ci, int(e)) for e in idx])
            return
        # one LSE row over every leaf: terms s c (leaf - z), s = +1 for max, -1 for min
        s = self.c if blk.kind == MAX else -self.c
        parts = [ch.affine(asm, None) for ch in blk.chunks]
        rows, cols, vals, const, off = [], [], [], [], 0
        for r, cl, v, k0 in parts:
            rows.append(r + off), cols.append(cl), vals.append(s * v), const.append(s * k0)
            off += k0.size
        rows.append(np.arange(off)), cols.append(np.full(off, zc)), vals.append(np.full(off, -s))
        asm.lse(off, np.concatenate(rows), np.concatenate(cols), np.concatenate(vals), np.concatenate(const),
                upper=blk.kind == MIN, keys=[(n, "lse")])

    # traversal -----------------------------------------------------------------------------------
    def _value(self, node: Formula, k: int):
        """A chunk holding the value of ``node`` at sample k (an atom, or the z of its own block)."""
        key = (id(node), k)
        if key not in self._values:
            if node.op == "separation":
                self._values[key] = Pairs(node.i, node.j, node.d, 1.0, [k])
            elif node.op == "not":  # nnf: a negated separation
                self._values[key] = Pairs(node.phi.i, node.phi.j, node.phi.d, -1.0, [k])
            else:
                self._values[key] = self._reduce(node.kind, self._terms(node, node.kind, k, False))
        return self._values[key]

    def _terms(self, node: Formula, kind: str, k: int, root: bool, nested: bool = False) -> list:
        """Leaf chunks of ``node``'s ``kind``-block at sample k.

        A min-kind child under a temporal operator gets its own block (shared by every window that
        sees it) except in the root block, which is evaluated once, so flattening costs nothing.
        """
        epi_min = kind == MIN and self.epigraph
        if node.op == "polytope" and node.kind != kind and epi_min:
            return [KeepOut(node.drone, node.A, node.b, self.c, [k])]
        if node.kind != kind or (nested and epi_min and not root and node.op in ("always", "polytope")):
            return [self._value(node, k)]
        return self.visit(node, kind, k, root, nested)

    def unhandled(self, node, *args):
        raise EncodingError(f"no optimizer encoding for {type(node).__name__}: {node}")

    def visit_polytope(self, node, kind, k, root, nested):
        return [Faces(node.drone, node.A, node.b, 1.0 if node.inside else -1.0, [k])]

    def visit_and(self, node, kind, k, root, nested):
        return [ch for p in node.phis for ch in self._terms(p, kind, k, root, nested)]

    visit_or = visit_and

    def visit_always(self, node, kind, k, root, nested):
        win = self._window(node, k)
        if not win:
            return []
        first = self._terms(node.phi, kind, win[0], root, True)
        if len(win) > 1 and all(isinstance(ch, (Pairs, Faces, KeepOut)) and ch.ks == [win[0]] for ch in first) \
                and len({ch.key() for ch in first}) == len(first):
            # atoms (one, or an and / or of them): their chunks at each sample of the window differ only in the
            # sample, so one chunk per atom holding them all is what merging the per-sample chunks by key makes
            # (``_reduce``), without calls per sample (G[0,T] over 496 pairs on 1,201 samples was 0.6 M calls at
            # 32 drones). Atoms with one key twice would merge in another order, so they take the loop.
            out = [_copy(ch) for ch in first]
            for ch in out:
                ch.ks = list(win)
            return out
        return first + [ch for kk in win[1:] for ch in self._terms(node.phi, kind, kk, root, True)]

    visit_eventually = visit_always

    def visit_until(self, node, kind, k, root, nested):
        out = []
        for kk in self._window(node, k):
            inner = list(self._terms(node.psi, MIN, kk, False, True))
            for j in range(k, kk + 1):
                inner.extend(self._terms(node.phi, MIN, j, False, True))
            out.append(self._reduce(MIN, inner))
        return out

    def _window(self, node, k: int) -> range:
        ka, kb = node._steps(self.Ts)
        return range(k + ka, min(k + kb, self.n_steps - 1) + 1)

    def _reduce(self, kind: str, chunks: list, force: bool = False):
        """One block over the chunks (merged by source, trees for big LSE blocks); a single leaf stays itself."""
        merged: dict = {}
        for ch in chunks:
            if isinstance(ch, float):  # an empty window's identity (+inf in a min) or absorbing value
                if ch == (np.inf if kind == MIN else -np.inf):
                    continue
                raise EncodingError(f"a {kind} block has an absorbing constant {ch}: the mission is decided "
                                    "without the trajectory")
            key = ch.key()
            if key in merged:
                if isinstance(ch, Blocks):
                    merged[key].ids.extend(ch.ids)
                else:
                    merged[key].ks.extend(ch.ks)
            else:
                merged[key] = _copy(ch)
        parts = list(merged.values())
        n = sum(p.size() for p in parts)
        if n == 0:
            return np.inf if kind == MIN else -np.inf
        if n == 1 and not force and not isinstance(parts[0], KeepOut):
            return parts[0]
        epi = kind == MIN and self.epigraph
        if not epi and n > self.fan_in:
            # LSE is associative: blocks of fan_in leaves, then a block of their values
            leaves = [(p, i) for p in parts for i in range(p.size())]
            subs = []
            for s in range(0, n, self.fan_in):
                group: dict = {}
                for p, i in leaves[s:s + self.fan_in]:
                    group.setdefault(id(p), (p, []))[1].append(i)
                subs.append(self._reduce(kind, [c for p, idx in group.values() for c in _subset(p, idx)]))
            return self._reduce(kind, subs, force)
        self.blocks.append(Block(kind, epi, parts, lazy=epi and n >= self.lazy_min_leaves))
        return Blocks([len(self.blocks) - 1])


def _copy(ch):
    if isinstance(ch, Blocks):
        return Blocks(list(ch.ids))
    out = type(ch)(**{k: getattr(ch, k) for k in ch.__dataclass_fields__})
    out.ks = list(ch.ks)
    return out


def _subset(ch, idx: list) -> list:
    """Chunks holding the elements idx of ``ch`` (to split an LSE block into a tree)."""
    if len(idx) == ch.size():
        return [_copy(ch)]
    if isinstance(ch, Blocks):
        return [Blocks([ch.ids[i] for i in idx])]
    if isinstance(ch, Faces):  # elements ordered (face, sample): one single-face chunk per element
        n = len(ch.ks)
        return [Faces(ch.drone, ch.A[i // n:i // n + 1], ch.b[i // n:i // n + 1], ch.sign, [ch.ks[i % n]]) for i in idx]
    out = _copy(ch)
    out.ks = [ch.ks[i] for i in idx]
    return [out]


class Affine:
    """Rows as affine maps of e = [p (positions, (drone, axis, sample)), z (block values), pair distances].

    ``linear`` rows are A e + a >= 0. ``lse`` rows, grouped by their number of terms m, are
    log sum_i exp(u_i) with u = A e + a, >= 0 (z below an LSE-max) or <= 0 (z below an LSE-min).
    ``build`` turns each group into one sparse product and a few whole-matrix operations on CasADi
    MX symbols, so creating the solver and its derivatives does not grow with the number of rows.
    """

    def __init__(self, n_drones: int, n_steps: int, n_blocks: int):
        self.D, self.M, self.n_z = n_drones, n_steps, n_blocks
        self.n_p = n_drones * 3 * n_steps
        self.pairs: dict = {}
        self._lin: list = []
        self._lse: dict = {}
        self._lin_keys: list = []
        self._lse_keys: dict = {}
        self.keys: list = []  # a name per row of ``build``'s g, in order (for warm starts)

    def p_col(self, drone: int, axis: int, ks) -> np.ndarray:
        return (drone * 3 + axis) * self.M + np.asarray(ks, int)

    def z_col(self, n):
        return self.n_p + np.asarray(n, int)

    def pair_col(self, i: int, j: int, k: int) -> int:
        key = (i, j, int(k))
        if key not in self.pairs:
            self.pairs[key] = len(self.pairs)
        return self.n_p + self.n_z + self.pairs[key]

    def linear(self, rows, cols, vals, const, z_col=None, keys=None) -> None:
        """Rows (affine leaf) - z >= 0 when ``z_col`` is given, else (affine) >= 0. ``keys`` name the rows."""
        n = const.size
        self._lin_keys.extend(keys if keys is not None else [None] * n)
        if z_col is not None:
            rows = np.concatenate([rows, np.arange(n)])
            cols = np.concatenate([cols, np.full(n, z_col)])
            vals = np.concatenate([vals, -np.ones(n)])
        self._lin.append((rows, cols, vals, const))

    def lse(self, m: int, rows, cols, vals, const, upper: bool, keys=None) -> None:
        """Rows log sum over m consecutive terms of exp(term); terms given as affine maps. ``keys`` name the rows."""
        self._lse.setdefault((m, upper), []).append((rows, cols, vals, const))
        self._lse_keys.setdefault((m, upper), []).extend(keys if keys is not None else [None] * (const.size // m))

    def build(self, p, z, p_map=None) -> tuple:
        """(g, lbg, ubg) on MX positions p (n_p,) and block values z (n_z,).

        ``p_map``: positions are a linear map of other variables, p = p_map @ x, and ``p`` is x. The
        map is folded into each row's sparse matrix here (A_p p_map, a product of constants), so the
        rows' graph, their derivatives and every evaluation of them skip the large map: in the exact
        stage (positions on the Ts grid, p_map 57,648 x 9,360 at 16 drones) each Hessian evaluation
        otherwise pushed every colour of its seed through it.
        """
        self.keys = []
        pairs = sorted(self.pairs, key=self.pairs.get)
        fold = (lambda A: A) if p_map is None else (lambda A: _fold(A, self.n_p, p_map))
        if pairs:
            i, j, k = (np.array([q[c] for q in pairs]) for c in range(3))
            a = np.concatenate([(i * 3 + ax) * self.M + k for ax in range(3)])
            b = np.concatenate([(j * 3 + ax) * self.M + k for ax in range(3)])
            n = len(pairs)
            Dm = scipy.sparse.csc_matrix((np.r_[np.ones(3 * n), -np.ones(3 * n)],
                                          (np.r_[np.arange(3 * n), np.arange(3 * n)], np.r_[a, b])),
                                         shape=(3 * n, self.n_p))
            diff = ca.reshape(ca.mtimes(to_dm(fold(Dm)), p), n, 3)
            norms = ca.sqrt(ca.sum2(diff**2))
            e = ca.vertcat(p, z, norms)
        else:
            e = ca.vertcat(p, z)
        ne = self.n_p + e.numel() - p.numel()  # the rows' columns: positions, then the rest of e
        g, lb, ub = [], [], []
        if self._lin:
            A, a = _stack(self._lin, ne)
            g.append(ca.mtimes(to_dm(fold(A)), e) + a)
            lb.append(np.zeros(a.size)), ub.append(np.full(a.size, np.inf))
            self.keys.extend(self._lin_keys)
        for (m, upper), parts in sorted(self._lse.items()):
            A, a = _stack(parts, ne)
            u = ca.reshape(ca.mtimes(to_dm(fold(A)), e) + a, m, a.size // m)
            g.append(ca.log(ca.sum1(ca.exp(u))).T)
            r = a.size // m
            lb.append(np.full(r, -np.inf) if upper else np.zeros(r))
            ub.append(np.zeros(r) if upper else np.full(r, np.inf))
            self.keys.extend(self._lse_keys[(m, upper)])
        if not g:
            return ca.MX(0, 1), np.zeros(0), np.zeros(0)
        return ca.vertcat(*g), np.concatenate(lb), np.concatenate(ub)


def _fold(A, n_p: int, p_map):
    """A over [p, rest] as a matrix over [x, rest], with p = p_map @ x."""
    A = scipy.sparse.csc_matrix(A)
    return scipy.sparse.hstack([A[:, :n_p] @ p_map, A[:, n_p:]], format="csc")


def _stack(parts, ne: int):
    rows, cols, vals, const, off = [], [], [], [], 0
    for r, c, v, k in parts:
        rows.append(np.asarray(r) + off), cols.append(np.asarray(c)), vals.append(np.asarray(v, float))
        const.append(np.asarray(k, float))
        off += np.asarray(k).size
    A = scipy.sparse.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(off, ne))
    return A, np.concatenate(const)

