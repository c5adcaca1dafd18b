"""Harness metrics: the same independent checks for every method's plan."""

from towerbench.metrics.checks import evaluate_plan, fcl_clearance

__all__ = ["evaluate_plan", "fcl_clearance"]
