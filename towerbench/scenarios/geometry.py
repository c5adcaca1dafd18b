"""Convex polytopes in H-representation {x : A x <= b}, validated, with vertices and FCL objects."""

from __future__ import annotations

import functools
import math

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, HalfspaceIntersection, QhullError

_EPS = 1e-9


MAX_COORD_M = 1e5  # 100 km: a tower inspection scene; beyond it the LPs and qhull lose their precision
MAX_FACES = 256  # faces or vertices of one region: more makes validation take minutes, not a better tower

class GeometryError(ValueError):
    """A region that is not a bounded convex polytope with volume."""


@dataclass(frozen=True)
class Region:
    """A named convex polytope. ``A`` rows are normalised, so ``b - A x`` are face distances (m)."""

    name: str
    A: np.ndarray
    b: np.ndarray
    vertices: np.ndarray = field(repr=False)
    box: tuple | None = field(default=None, repr=False)  # (lo, hi) when axis-aligned

    # constructors ----------------------------------------------------------------------------
    @classmethod
    def from_halfspaces(cls, name: str, A, b, box=None) -> "Region":
        try:
            A = np.atleast_2d(np.asarray(A, dtype=float))
            b = np.asarray(b, dtype=float).reshape(-1)
        except (TypeError, ValueError) as e:
            raise GeometryError(f"region {name!r}: A and b must be numeric ({e})") from None
        if A.ndim != 2 or A.shape[1] != 3 or A.shape[0] != b.size:
            raise GeometryError(
                f"region {name!r}: A must have shape (m, 3) and b shape (m,) (got A {A.shape}, b {b.shape})"
            )
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(b))):
            raise GeometryError(f"region {name!r}: A and b must be finite (NaN or inf found)")
        A, b, verts = _validated(name, A.shape, A.tobytes(), b.tobytes())
        return cls(name, A.copy(), b.copy(), verts.copy(), box)

    @staticmethod
    def _validate(name: str, A: np.ndarray, b: np.ndarray):
        """(A, b) normalised and the vertices, or GeometryError: seven LPs and a qhull call (``_validated``)."""
        norms = np.linalg.norm(A, axis=1)
        if np.any(norms < _EPS):
            raise GeometryError(f"region {name!r}: row {int(np.argmin(norms))} of A is zero")
        A, b = A / norms[:, None], b / norms
        if np.max(np.abs(b)) > MAX_COORD_M:
            raise GeometryError(f"region {name!r}: every face must lie within {MAX_COORD_M:g} m of the origin "
                                f"(got {np.max(np.abs(b)):.3g} m)")
        center, radius = _chebyshev(A.shape, A.tobytes(), b.tobytes())  # the LP Region.center asks again
        if center is None:
            raise GeometryError(f"region {name!r} is empty (its half-spaces have no common point)")
        if radius <= 1e-6:
            raise GeometryError(f"region {name!r} is flat: it has no volume (inscribed radius {radius:.3g} m)")
        if not _bounded(A):  # then one LP per axis and sign says which way it is unbounded
            for axis in range(3):
                for sign in (1.0, -1.0):
                    cost = np.zeros(3)
                    cost[axis] = -sign
                    res = linprog(cost, A_ub=A, b_ub=b, bounds=[(None, None)] * 3, method="highs")
                    if res.status == 3:
                        raise GeometryError(f"region {name!r} is unbounded along {'+-'[sign < 0]}{'xyz'[axis]}")
        try:
            hs = HalfspaceIntersection(np.hstack([A, -b[:, None]]), center)
        except QhullError as e:  # pragma: no cover - guarded by the checks above
            first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            raise GeometryError(f"region {name!r}: vertex enumeration failed ({first})") from None
        return A, b, _unique_rows(hs.intersections)

    @classmethod
    def from_box(cls, name: str, lo, hi) -> "Region":
        try:
            lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        except (TypeError, ValueError):
            raise GeometryError(f"region {name!r}: box lo and hi must be numbers (got lo {lo!r}, hi {hi!r})") from None
        if lo.shape != (3,) or hi.shape != (3,):
            raise GeometryError(f"region {name!r}: box lo and hi must be 3-vectors (got {lo.tolist()}, {hi.tolist()})")
        if not np.all(np.isfinite(lo)) or not np.all(np.isfinite(hi)):
            raise GeometryError(f"region {name!r}: box corners must be finite (got lo {lo.tolist()}, hi {hi.tolist()})")
        if np.any(hi <= lo):
            raise GeometryError(f"region {name!r}: box needs lo < hi on every axis (got lo {lo.tolist()}, hi {hi.tolist()})")
        A = np.vstack([np.eye(3), -np.eye(3)])
        return cls.from_halfspaces(name, A, np.concatenate([hi, -lo]), box=(lo, hi))

    @classmethod
    def from_prism(cls, name: str, center, apothem: float, sides: int, z) -> "Region":
        """Right prism with a regular ``sides``-gon section circumscribing a circle of radius ``apothem``."""
        if isinstance(sides, bool) or not isinstance(sides, (int, float)) or not math.isfinite(sides) \
                or int(sides) != sides or not 3 <= sides <= MAX_FACES:
            raise GeometryError(f"region {name!r}: prism sides must be an integer in 3..{MAX_FACES} (got {sides!r})")
        if not (isinstance(apothem, (int, float)) and np.isfinite(apothem) and apothem > 0):
            raise GeometryError(f"region {name!r}: prism apothem must be > 0 (got {apothem})")
        try:
            cx, cy = map(float, center)
            z0, z1 = map(float, z)
        except (TypeError, ValueError):
            raise GeometryError(f"region {name!r}: prism center must be [x, y] and z [z0, z1] numbers "
                                f"(got center {center!r}, z {z!r})") from None
        if not (np.isfinite([cx, cy, z0, z1]).all() and z1 > z0):
            raise GeometryError(f"region {name!r}: prism needs a finite center and z0 < z1 (got {center!r}, {z!r})")
        ang = 2 * np.pi * np.arange(int(sides)) / sides
        A = np.vstack([np.c_[np.cos(ang), np.sin(ang), np.zeros(int(sides))], [0, 0, 1], [0, 0, -1]])
        b = np.concatenate([np.cos(ang) * cx + np.sin(ang) * cy + apothem, [z1, -z0]])
        return cls.from_halfspaces(name, A, b)

    @classmethod
    def from_vertices(cls, name: str, vertices) -> "Region":
        try:
            V = np.asarray(vertices, dtype=float)
        except (TypeError, ValueError):
            raise GeometryError(f"region {name!r}: vertices must be numbers (got {vertices!r})") from None
        if V.ndim != 2 or V.shape[1] != 3 or V.shape[0] < 4 or not np.all(np.isfinite(V)):
            raise GeometryError(f"region {name!r}: vertices must be a finite (n >= 4, 3) list (got shape {V.shape})")
        try:
            hull = ConvexHull(V)
        except QhullError:
            raise GeometryError(f"region {name!r} is flat: its vertices span no volume") from None
        if len(hull.vertices) != len(V):
            inner = sorted(set(range(len(V))) - set(hull.vertices))
            raise GeometryError(f"region {name!r}: vertex list is not convex (vertices {inner} lie inside the hull)")
        eq = hull.equations
        return cls.from_halfspaces(name, eq[:, :3], -eq[:, 3])

    @classmethod
    def from_config(cls, name: str, spec: dict) -> "Region":
        """One of ``box: {lo, hi}``, ``prism: {center, apothem, sides, z}``, ``A`` + ``b``, ``vertices``."""
        keys = {k for k in ("box", "prism", "A", "vertices") if k in spec}
        if len(keys) != 1:
            raise GeometryError(
                f"region {name!r} needs exactly one of box, prism, A/b or vertices (got {sorted(spec)})"
            )
        kind = next(iter(keys))
        try:
            if kind == "box":
                return cls.from_box(name, spec["box"]["lo"], spec["box"]["hi"])
            if kind == "prism":
                p = spec["prism"]
                return cls.from_prism(name, p["center"], p["apothem"], p["sides"], p["z"])
            if kind == "A":
                if "b" not in spec:
                    raise GeometryError(f"region {name!r}: A given without b")
                if len(spec["A"]) > MAX_FACES:
                    raise GeometryError(f"region {name!r}: at most {MAX_FACES} half-spaces (got {len(spec['A'])})")
                return cls.from_halfspaces(name, spec["A"], spec["b"])
            if len(spec["vertices"]) > MAX_FACES:
                raise GeometryError(f"region {name!r}: at most {MAX_FACES} vertices (got {len(spec['vertices'])})")
            return cls.from_vertices(name, spec["vertices"])
        except (KeyError, TypeError, IndexError) as e:
            raise GeometryError(f"region {name!r}: {kind} is malformed ({type(e).__name__}: {e}); see the README's "
                                f"scenario format") from None

    # queries ---------------------------------------------------------------------------------
    def signed_distance_faces(self, points) -> np.ndarray:
        """min_i (b_i - a_i.x): > 0 inside (a lower bound of depth), < 0 outside."""
        P = np.atleast_2d(points)
        return np.min(self.b[None, :] - P @ self.A.T, axis=1)

    def contains(self, points, margin: float = 0.0) -> np.ndarray:
        return self.signed_distance_faces(points) > margin

    @functools.cached_property
    def center(self) -> np.ndarray:
        """The Chebyshev centre (one linear program, computed once per polytope and process)."""
        c = _chebyshev(self.A.shape, self.A.tobytes(), self.b.tobytes())[0]
        if c is not None:
            c = c.copy()
            c.setflags(write=False)
        return c

    def hull_faces(self) -> list[np.ndarray]:
        """Polygons (vertex arrays, ordered) of every facet, for drawing."""
        polys = []
        for a, b in zip(self.A, self.b):
            on = self.vertices[np.abs(self.vertices @ a - b) < 1e-6]
            if len(on) < 3:
                continue
            c = on.mean(axis=0)
            u = on[0] - c
            u /= np.linalg.norm(u)
            w = np.cross(a, u)
            ang = np.arctan2((on - c) @ w, (on - c) @ u)
            polys.append(on[np.argsort(ang)])
        return polys

    def fcl_object(self):
        """A volumetric FCL object: Box for axis-aligned boxes, Convex otherwise (never a hollow mesh)."""
        import fcl

        if self.box is not None:
            lo, hi = self.box
            return fcl.CollisionObject(fcl.Box(*(hi - lo)), fcl.Transform((lo + hi) / 2))
        hull = ConvexHull(self.vertices)
        faces = []
        for simplex, eq in zip(hull.simplices, hull.equations):
            a, b, c = self.vertices[simplex]
            if np.cross(b - a, c - a) @ eq[:3] < 0:  # outward winding
                simplex = simplex[[0, 2, 1]]
            faces.extend([3, *simplex])
        return fcl.CollisionObject(fcl.Convex(self.vertices, len(hull.simplices), np.asarray(faces)), fcl.Transform())

    def to_json(self) -> dict:
        return {"name": self.name, "A": self.A.tolist(), "b": self.b.tolist(), "vertices": self.vertices.tolist()}


@functools.lru_cache(maxsize=4096)
def _validated(name: str, shape: tuple, A_bytes: bytes, b_bytes: bytes):
    """Region._validate for one (name, A, b), computed once per process: a scenario is built by validation
    and again by the run (and a test session builds the same scenes over and over), and its LPs were most
    of a short run's time. The arrays come back copied, so the cached ones are never changed."""
    A = np.frombuffer(A_bytes, dtype=float).reshape(shape).copy()
    b = np.frombuffer(b_bytes, dtype=float).copy()
    return Region._validate(name, A, b)


@functools.lru_cache(maxsize=4096)
def _chebyshev(shape: tuple, A_bytes: bytes, b_bytes: bytes) -> tuple[np.ndarray | None, float]:
    """``chebyshev_center`` of one (A, b), solved once per process: by validation, then by Region.center."""
    return chebyshev_center(np.frombuffer(A_bytes, dtype=float).reshape(shape), np.frombuffer(b_bytes, dtype=float))


def _bounded(A: np.ndarray) -> bool:
    """True when every {x : A x <= b} is bounded, shown without an LP: each axis direction c = +-e_i is within 0.5
    of the cone of A's rows (NNLS: c = A^T y + r, y >= 0, |r| < 0.5). A direction d with A d <= 0 would then have
    |d_i| = |c.d| <= |r| |d| on every axis, so |d| <= sqrt(3)/2 |d|: d = 0. False: an LP per direction decides."""
    from scipy.optimize import nnls

    for axis in range(3):
        for sign in (1.0, -1.0):
            c = np.zeros(3)
            c[axis] = sign
            if nnls(A.T, c)[1] >= 0.5:
                return False
    return True


def chebyshev_center(A: np.ndarray, b: np.ndarray) -> tuple[np.ndarray | None, float]:
    """Centre and radius of the largest ball inside {A x <= b} (rows of A normalised)."""
    n = np.linalg.norm(A, axis=1)
    res = linprog(np.r_[0, 0, 0, -1.0], A_ub=np.hstack([A, n[:, None]]), b_ub=b,
                  bounds=[(None, None)] * 3 + [(None, 1e6)], method="highs")
    if res.status != 0 or res.x[3] < 0:
        return None, -np.inf if res.status == 0 else float("nan")
    return res.x[:3], float(res.x[3])


def _unique_rows(x: np.ndarray, decimals: int = 9) -> np.ndarray:
    _, idx = np.unique(np.round(x, decimals), axis=0, return_index=True)
    return x[np.sort(idx)]
