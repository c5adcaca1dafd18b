"""One visitor base over the formula nodes: every walker of the tree (nnf, the optimizer's encodings, the MILP's
lowering, the viewer's parts) is a subclass of it (rtamt's pattern).

``Visitor.visit(node, *args)`` calls the method named for the node's operator
(``visit_polytope``, ``visit_separation``, ``visit_not``, ``visit_and``, ``visit_or``,
``visit_always``, ``visit_eventually``, ``visit_until``) with the same arguments. The base names
every operator and refuses each one with the walker's ``unhandled`` error, so a walker states
what it handles, and a new operator (a node class with a new ``op``) fails loudly in every
walker at once. The exact semantics stays on the nodes: it is the judge, short and fast.
"""

from __future__ import annotations

from typing import Any

# every operator of the formula tree: Formula subclasses name theirs in ``op``
OPS = ("polytope", "separation", "not", "and", "or", "always", "eventually", "until")


class Visitor:
    """Base of the tree walkers: ``visit`` dispatches on ``node.op``; a rule not given is ``unhandled``."""

    def visit(self, node, *args, **kw) -> Any:
        op = getattr(node, "op", None)
        if op not in OPS:
            raise TypeError(f"{type(self).__name__}: {type(node).__name__} is no formula node of {', '.join(OPS)}")
        return getattr(self, f"visit_{op}")(node, *args, **kw)

    def unhandled(self, node, *args, **kw) -> Any:
        """What a walker does with a node it has no rule for (default: TypeError naming both)."""
        raise TypeError(f"{type(self).__name__} has no rule for {type(node).__name__}: {node}")

    def visit_polytope(self, node, *args, **kw):
        return self.unhandled(node, *args, **kw)

    def visit_separation(self, node, *args, **kw):
        return self.unhandled(node, *args, **kw)

    def visit_not(self, node, *args, **kw):
        return self.unhandled(node, *args, **kw)

    def visit_and(self, node, *args, **kw):
        return self.unhandled(node, *args, **kw)

    def visit_or(self, node, *args, **kw):
        return self.unhandled(node, *args, **kw)

    def visit_always(self, node, *args, **kw):
        return self.unhandled(node, *args, **kw)

    def visit_eventually(self, node, *args, **kw):
        return self.unhandled(node, *args, **kw)

    def visit_until(self, node, *args, **kw):
        return self.unhandled(node, *args, **kw)


class Drones(Visitor):
    """The 0-based drones a (sub-)formula speaks of: ``Drones().visit(phi)`` is a set."""

    def visit_polytope(self, node) -> set[int]:
        return {node.drone}

    def visit_separation(self, node) -> set[int]:
        return {node.i, node.j}

    def visit_not(self, node) -> set[int]:
        return set().union(*(self.visit(c) for c in node.children))

    visit_and = visit_or = visit_always = visit_eventually = visit_until = visit_not
