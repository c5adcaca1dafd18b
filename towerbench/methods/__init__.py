"""Planning methods. Each has ``plan(scenario, *, seed) -> PlanResult`` and never grades itself."""

from towerbench.methods.base import Method, PlanResult, Status, Trajectory

__all__ = ["Method", "PlanResult", "Status", "Trajectory"]
