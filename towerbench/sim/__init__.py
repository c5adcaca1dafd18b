"""Closed-loop flight: a rigid-body quadrotor (RotorPy) tracking a plan, disturbances, the replanner."""

from towerbench.sim.disturbance import Disturbances, Gust, Push
from towerbench.sim.flight import FlightConfig, FlightResult, fly, flight_metrics
from towerbench.sim.vehicle import F450

__all__ = ["Disturbances", "F450", "FlightConfig", "FlightResult", "Gust", "Push", "fly", "flight_metrics"]
