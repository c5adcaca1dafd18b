"""Load a saved run directory (result.json, trajectory.csv, scenario.json) without re-planning."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from towerbench.scenarios import Scenario, scenario_from_json


class MissingRunError(FileNotFoundError):
    pass


@dataclass(frozen=True)
class RunData:
    path: Path
    row: dict
    scenario: Scenario
    t: np.ndarray  # (n_steps,)
    p: np.ndarray  # (n_drones, n_steps, 3)
    v: np.ndarray
    a: np.ndarray

    @property
    def label(self) -> str:
        return f"{self.row['scenario']} / {self.row['method']} / seed {self.row['seed']}"


def load_run(path: str | Path) -> RunData:
    path = Path(path)
    missing = [f for f in ("result.json", "scenario.json", "trajectory.csv") if not (path / f).is_file()]
    if missing:
        raise MissingRunError(
            f"{path}: no saved run here (missing {', '.join(missing)}); run `towerbench` (or `make run`) first")
    row = json.loads((path / "result.json").read_text())
    scn = scenario_from_json(json.loads((path / "scenario.json").read_text()))
    df = pd.read_csv(path / "trajectory.csv").sort_values(["drone", "t"])
    drones = sorted(df["drone"].unique())
    t = df[df["drone"] == drones[0]]["t"].to_numpy()
    stack = {k: np.stack([df[df["drone"] == d][[f"{k}{a}" if k != "p" else a for a in "xyz"]].to_numpy()
                          for d in drones]) for k in ("p", "v", "a")}
    return RunData(path, row, scn, t, stack["p"], stack["v"], stack["a"])


@dataclass(frozen=True)
class FlightData:
    """A flown run: the plan (RunData), the flown states and the reference tracked, and flight.json."""

    run: RunData
    p: np.ndarray  # flown positions (n_drones, n_steps, 3)
    v: np.ndarray
    ref: np.ndarray  # reference tracked (plan with replanned segments)
    events: dict  # flight.json: disturbances, triggers, segments


def load_flight(path: str | Path) -> FlightData:
    path = Path(path)
    run = load_run(path)
    missing = [f for f in ("flown.csv", "flight.json") if not (path / f).is_file()]
    if missing:
        raise MissingRunError(f"{path}: not a flown run (missing {', '.join(missing)}); run `towerbench ... "
                              f"flight=nominal` (or `towerbench experiment=flight`) first")
    df = pd.read_csv(path / "flown.csv").sort_values(["drone", "t"])
    drones = sorted(df["drone"].unique())

    def stack(cols):
        return np.stack([df[df["drone"] == d][cols].to_numpy() for d in drones])

    return FlightData(run, stack(["x", "y", "z"]), stack(["vx", "vy", "vz"]), stack(["ref_x", "ref_y", "ref_z"]),
                      json.loads((path / "flight.json").read_text()))
