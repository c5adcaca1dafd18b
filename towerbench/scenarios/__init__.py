"""Scenarios: geometry, drones and the mission formula."""

from towerbench.scenarios.geometry import GeometryError, Region
from towerbench.scenarios.scenario import (
    Home,
    Params,
    Scenario,
    ScenarioError,
    Target,
    build_scenario,
    scenario_from_json,
)

__all__ = ["GeometryError", "Home", "Params", "Region", "Scenario", "ScenarioError", "Target", "build_scenario", "scenario_from_json"]
