"""IPOPT as every NLP of the house calls it: its options, its return statuses, and a probe of its linear solvers."""

from __future__ import annotations

import functools
import os
import sys

import casadi as ca

from towerbench.contract import Status

# IPOPT's return_status -> the contract's Status; anything else is an error
STATUS = {
    "Solve_Succeeded": Status.SOLVED,
    "Solved_To_Acceptable_Level": Status.ACCEPTABLE,
    "Maximum_Iterations_Exceeded": Status.ITERATION_LIMIT,
    "Maximum_CpuTime_Exceeded": Status.TIMEOUT,
    "Maximum_WallTime_Exceeded": Status.TIMEOUT,
    "Infeasible_Problem_Detected": Status.INFEASIBLE,
}


def converged(return_status: str) -> bool:
    """IPOPT reached its tolerance (or the acceptable one)."""
    return STATUS.get(return_status) in (Status.SOLVED, Status.ACCEPTABLE)


def options(*, max_iter: int, tol: float, mu_strategy: str, max_wall_time: float, print_level: int = 0,
            linear_solver: str | None = None, mumps_pivot_order: int | None = None,
            mu_max: float | None = None) -> dict:
    """The ``nlpsol`` options of one IPOPT solve; ``print_level >= 3`` adds IPOPT's timing table.

    A linear solver left as None is IPOPT's default (MUMPS); the pivot order applies to MUMPS only.
    ``mu_max`` caps the barrier parameter of the adaptive update (None: IPOPT's own cap, 1e5).
    """
    opts = {
        "print_time": False,
        "ipopt.print_level": print_level,
        "ipopt.sb": "yes",
        "ipopt.max_iter": max_iter,
        "ipopt.max_wall_time": max_wall_time,
        "ipopt.tol": tol,
        "ipopt.mu_strategy": mu_strategy,
    }
    if linear_solver is not None:
        opts["ipopt.linear_solver"] = linear_solver
        if linear_solver == "mumps" and mumps_pivot_order is not None:
            opts["ipopt.mumps_pivot_order"] = mumps_pivot_order
    if mu_max is not None:
        opts["ipopt.mu_max"] = mu_max
    if print_level >= 3:
        opts["ipopt.print_timing_statistics"] = "yes"
    return opts


def warm_start(mu_init: float) -> dict:
    """Options of a re-solve that starts from the last solution's primal and dual values."""
    return {"ipopt.warm_start_init_point": "yes", "ipopt.mu_init": mu_init, "ipopt.warm_start_bound_push": 1e-6,
            "ipopt.warm_start_slack_bound_push": 1e-6, "ipopt.warm_start_mult_bound_push": 1e-6}


@functools.lru_cache(maxsize=16)
def rejects(linear_solver: str) -> str | None:
    """None when this IPOPT build solves with ``linear_solver`` (a one-variable probe), else why not.

    IPOPT only says so at the first solve, so a plan would fail after its build; the probe
    takes a few milliseconds and lets ``validate`` reject the option before anything runs.
    """
    x = ca.SX.sym("x")
    sys.stdout.flush()
    saved = os.dup(1)  # IPOPT prints its option table to fd 1 when it rejects an option
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
        s = ca.nlpsol("probe", "ipopt", {"x": x, "f": (x - 1) ** 2},
                      {"ipopt.linear_solver": linear_solver, "ipopt.print_level": 0, "print_time": 0,
                       "ipopt.sb": "yes"})
        s(x0=0)
        status = s.stats().get("return_status", "")
    except RuntimeError as e:
        return str(e).strip().splitlines()[-1].split(": ")[-1]
    finally:
        os.dup2(saved, 1)
        os.close(saved)
    return None if status == "Solve_Succeeded" else status
