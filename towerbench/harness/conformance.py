"""Does a method keep the contract? ``python -m towerbench.check_method method=NAME [overrides]``.

Each check prints one line, ``ok`` or ``FAIL`` (or ``skip``, with the reason), and the command
exits 0 only when none failed:

1. the config builds and ``validate`` accepts it on the scenario (default power_tower_2d4t_short);
2. ``validate`` (or the constructor) refuses an unknown option, and a number option given as text,
   with a ValueError that names it;
3. ``plan`` returns a PlanResult whose trajectory lies on the scenario's Ts grid: (drones, samples, 3)
   positions, velocities and accelerations, finite, with a Status;
4. the same seed gives the same trajectory (unless the method's class says ``deterministic = False``);
5. through the real CLI, in a child process as every run: a method that raises is an ``error`` row,
   one that hangs a ``timeout`` row within ``harness.timeout_s``, and a NaN in its output (its own
   plan, one sample set to NaN) an ``invalid_output`` row. The method is wrapped (``Raising``,
   ``Hanging``, ``NaNOutput`` below) and built and validated in the child with its own module and
   options, as it would be in a sweep.

Overrides are the CLI's, so a method outside the package is found the way the CLI finds it:
``hydra.searchpath=[file:///path/to/conf]`` for its YAML and PYTHONPATH for its module.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from omegaconf import DictConfig, OmegaConf

from towerbench.contract import PlanResult, Status
from towerbench.harness.config import CONF_DIR, build_method_from_cfg, validate

DEFAULT_SCENARIO = "power_tower_2d4t_short"
UNKNOWN = "no_such_option_for_conformance"


@dataclass
class Check:
    name: str
    outcome: str  # ok, FAIL or skip
    detail: str = ""

    def __str__(self) -> str:
        return f"{self.outcome:<4}  {self.name}" + (f": {self.detail}" if self.detail else "")


def compose(args: list[str]) -> DictConfig:
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        return hydra_compose(config_name="config", overrides=args)


def _with_scenario(args: list[str]) -> list[str]:
    return args if any(a.startswith("scenario=") for a in args) else [f"scenario={DEFAULT_SCENARIO}", *args]


def _refuses(args: list[str], key: str) -> Check | None:
    """None when composing and validating ``args`` raises a ValueError that names ``key``; else why not."""
    try:
        validate(compose(args))
    except ValueError as e:
        return None if key in str(e) else Check("", "FAIL", f"refused, but the message does not name {key}: {e}")
    except Exception as e:  # noqa: BLE001 - any other exception is the failure this check reports
        return Check("", "FAIL", f"raised {type(e).__name__} instead of a ValueError naming {key}: {e}")
    return Check("", "FAIL", f"accepted {key}")


def check_options(args: list[str], cfg: DictConfig) -> list[Check]:
    out = []
    bad = _refuses([*args, f"+method.{UNKNOWN}=1"], UNKNOWN)
    out.append(Check("validate refuses an unknown option, naming it", "ok" if bad is None else bad.outcome,
                     f"method.{UNKNOWN}=1" if bad is None else bad.detail))
    numbers = [k for k, v in OmegaConf.to_container(cfg.method, resolve=True).items()
               if isinstance(v, (int, float)) and not isinstance(v, bool) and not k.startswith("_")]
    if not numbers:
        out.append(Check("validate refuses a number option given as text", "skip", "the method has no number option"))
    else:
        key = numbers[0]
        bad = _refuses([*args, f"method.{key}='many'"], key)
        if bad is not None and bad.detail.startswith("accepted"):  # what to do about it
            bad = Check("", bad.outcome, f"{bad.detail}='many'; make the options fields of the method's dataclass "
                                         f"with towerbench.options.option (as examples/waypoints does), or raise "
                                         f"a ValueError naming the key in validate")
        out.append(Check("validate refuses a number option given as text, naming it",
                         "ok" if bad is None else bad.outcome, f"method.{key}='many'" if bad is None else bad.detail))
    return out


def check_plan(scn, method, seed: int = 0) -> tuple[list[Check], PlanResult | None, float]:
    t0 = time.perf_counter()
    try:
        result = method.plan(scn, seed=seed)
    except Exception as e:  # noqa: BLE001
        return [Check("plan returns a PlanResult on the Ts grid", "FAIL", f"raised {type(e).__name__}: {e}")], None, \
            time.perf_counter() - t0
    took = time.perf_counter() - t0
    name = "plan returns a PlanResult on the Ts grid"
    if not isinstance(result, PlanResult):
        return [Check(name, "FAIL", f"returned {type(result).__name__}")], None, took
    if not isinstance(result.status, Status):
        return [Check(name, "FAIL", f"status {result.status!r} is no towerbench.contract.Status")], result, took
    tr = result.trajectory
    if tr is None:
        outcome = "FAIL" if result.status.has_plan else "ok"
        return [Check(name, outcome, f"no trajectory, status {result.status.value}")], result, took
    prm = scn.params
    want = (scn.n_drones, prm.n_steps, 3)
    grid = np.arange(prm.n_steps) * prm.Ts
    problems = [f"{k} has shape {np.shape(getattr(tr, k))}, not {want}" for k in ("p", "v", "a")
                if np.shape(getattr(tr, k)) != want]
    if np.shape(tr.t) != grid.shape or not np.allclose(tr.t, grid, atol=1e-9):
        problems.append(f"t is not the Ts grid 0, {prm.Ts:g}, ..., {prm.T:g} s")
    if not problems and not all(np.isfinite(getattr(tr, k)).all() for k in ("t", "p", "v", "a")):
        problems.append("values that are not finite")
    detail = "; ".join(problems) or f"status {result.status.value}, {want[0]} drones x {want[1]} samples, {took:.2f} s"
    return [Check(name, "FAIL" if problems else "ok", detail)], result, took


def check_determinism(scn, make_method, first: PlanResult | None) -> Check:
    name = "the same seed gives the same trajectory"
    method = make_method()
    if getattr(type(method), "deterministic", True) is False:
        return Check(name, "skip", f"{type(method).__name__}.deterministic is False")
    if first is None or first.trajectory is None:
        return Check(name, "skip", "no trajectory to compare")
    try:
        again = method.plan(scn, seed=0)
    except Exception as e:  # noqa: BLE001
        return Check(name, "FAIL", f"the second plan raised {type(e).__name__}: {e}")
    same = again.trajectory is not None and all(
        np.array_equal(getattr(first.trajectory, k), getattr(again.trajectory, k)) for k in ("t", "p", "v", "a"))
    if same:
        return Check(name, "ok", "seed 0 twice, from a fresh instance: equal to the last bit")
    diff = np.abs(first.trajectory.p - again.trajectory.p).max() if again.trajectory is not None else float("nan")
    return Check(name, "FAIL", f"seed 0 twice differ by up to {diff:.3g} m (set deterministic = False if it is "
                               f"random by design, and seed it from `seed` otherwise)")


# the hanging run never plans: its timeout need only cover the child's start (a fork of the CLI process, or a fresh
# interpreter's imports, about 2 s, where it cannot fork) and the method's build and validate
HARNESS_TIMEOUT_S = 5.0
IN_HARNESS = (("Raising", "error", "a method that raises is an error row"),
              ("Hanging", "timeout", f"a method that hangs is a timeout row within harness.timeout_s={HARNESS_TIMEOUT_S:g}"),
              ("NaNOutput", "invalid_output", "a NaN in its output is an invalid_output row"))


def start_in_harness(args: list[str], cfg: DictConfig, runs: str) -> list[Future]:
    """The three wrapped runs through the CLI (raise -> error, hang -> timeout, NaN -> invalid_output), started
    side by side into ``runs``: each is its own ``towerbench`` process, so they wait on each other for nothing,
    and the hanging one's wait passes while the others (and the in-process checks) run.

    Each process is a fork of this one that calls the CLI's entry point (``towerbench.__main__.main``, as
    ``towerbench ARGS``, its runs' children forks of it as the command's are): this process has planned nothing
    yet and runs one thread, and the fork spares each the interpreter and imports a fresh one would spend
    (about 1.3 s of CPU). Where this process cannot fork (or runs other threads), a fresh ``python -m towerbench``."""
    target = cfg.method.get("_target_")
    started = [(_start_cli(args, target, runs, wrapper, want), want, name) for wrapper, want, name in IN_HARNESS]
    pool = ThreadPoolExecutor(max_workers=len(IN_HARNESS), thread_name_prefix="check_method")
    try:
        return [pool.submit(_finish_cli, cli, want, name) for cli, want, name in started]
    finally:
        pool.shutdown(wait=False)


@dataclass
class _Cli:
    """One started CLI run: its process (a fork's pid or a Popen), its runs folder and wrapper, when it started."""

    runs: Path
    wrapper: str
    t0: float
    pid: int | None = None
    out: Path | None = None  # the fork's stdout and stderr
    proc: subprocess.Popen | None = None


def _start_cli(args: list[str], target: str, runs: str, wrapper: str, want: str) -> _Cli:
    # a runs folder of its own: its rows are read when its process has ended, while the other two may still be
    # committing theirs (a run's files pass through the folder's staging area, where they come and go)
    folder = Path(runs) / wrapper.lower()
    cli_args = [*args, f"method._target_={__name__}.{wrapper}", f"+method.inner_target={target}", f"runs_dir={folder}"]
    if want == "timeout":
        cli_args.append(f"harness.timeout_s={HARNESS_TIMEOUT_S:g}")
    t0 = time.perf_counter()
    if not hasattr(os, "fork") or threading.active_count() > 1:  # a fork copies the calling thread alone
        proc = subprocess.Popen([sys.executable, "-m", "towerbench", *cli_args], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=os.environ.copy())
        return _Cli(folder, wrapper, t0, proc=proc)
    out = Path(runs) / f"{wrapper.lower()}.log"
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child: towerbench ARGS, its output into the log
        code = 1
        try:
            fd = os.open(out, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
            os.dup2(os.open(os.devnull, os.O_RDONLY), 0)
            os.dup2(fd, 1)
            os.dup2(fd, 2)
            from hydra.core.global_hydra import GlobalHydra

            import towerbench.__main__ as entry
            from towerbench.harness.isolate import enable_forked_runs

            GlobalHydra.instance().clear()
            sys.argv = ["towerbench", *cli_args]
            enable_forked_runs()
            try:
                entry.main()
                code = 0
            except SystemExit as e:
                code = e.code if isinstance(e.code, int) else 1
        except BaseException:
            import traceback

            traceback.print_exc()
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    return _Cli(folder, wrapper, t0, pid=pid, out=out)


def _finish_cli(cli: _Cli, want: str, name: str) -> Check:
    limit = HARNESS_TIMEOUT_S + 120 if want == "timeout" else None
    if cli.proc is not None:
        try:
            _, stderr = cli.proc.communicate(timeout=limit)
        except subprocess.TimeoutExpired:
            cli.proc.kill()
            _, stderr = cli.proc.communicate()
        code = cli.proc.returncode
    else:
        code = _wait(cli.pid, limit)
        stderr = cli.out.read_text(errors="replace") if cli.out.is_file() else ""
    took = time.perf_counter() - cli.t0
    rows = _rows_of(cli.runs, cli.wrapper)
    if len(rows) != 1:
        tail = " | ".join(stderr.strip().splitlines()[-2:])
        return Check(name, "FAIL", f"{len(rows)} rows (exit {code}; {tail})")
    row = rows[0]
    ok = row["status"] == want and not row["success"] and (want != "timeout" or took < HARNESS_TIMEOUT_S + 60)
    return Check(name, "ok" if ok else "FAIL",
                 f"status {row['status']}" + (f", after {took:.0f} s" if want == "timeout" else "")
                 + ("" if ok else f" (wanted {want})"))


def _wait(pid: int, limit: float | None) -> int:
    """The exit code of the forked CLI run (negative: the signal that ended it), killed past ``limit`` seconds."""
    deadline = None if limit is None else time.monotonic() + limit
    while True:
        done, status = os.waitpid(pid, 0 if deadline is None else os.WNOHANG)
        if done:
            return os.waitstatus_to_exitcode(status)
        if time.monotonic() > deadline:
            os.kill(pid, 9)
            return os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1])
        time.sleep(0.05)


def _rows_of(runs: Path, wrapper: str) -> list[dict]:
    """The rows whose config's _target_ is this module's ``wrapper`` (committed runs: not the staging area)."""
    from towerbench.harness.rundir import STAGING

    out = []
    for p in runs.rglob("result.json"):
        if STAGING in p.relative_to(runs).parts:
            continue
        cfg = OmegaConf.load(p.parent / "config.yaml")
        if str(cfg.method.get("_target_", "")).endswith(f".{wrapper}"):
            out.append(json.loads(p.read_text()))
    return out


def run_checks(argv: list[str]) -> list[Check]:
    args = _with_scenario(list(argv))
    try:
        cfg = compose(args)
        scn, method, _ = validate(cfg)
    except Exception as e:  # noqa: BLE001 - reported as the first check
        return [Check("the config builds and validate accepts it", "FAIL", f"{type(e).__name__}: {e}")]
    checks = [Check("the config builds and validate accepts it", "ok",
                    f"{type(method).__name__} on {scn.name} ({cfg.method._target_})")]
    checks += check_options(args, cfg)
    with tempfile.TemporaryDirectory(prefix="towerbench-conformance-") as runs:
        in_harness = start_in_harness(args, cfg, runs)
        plan_checks, first, _ = check_plan(scn, method)
        checks += plan_checks
        checks.append(check_determinism(scn, lambda: build_method_from_cfg(cfg.method), first))
        checks += [f.result() for f in in_harness]
    return checks


class _Wrapped:
    """The method ``inner_target`` with its options, run by the harness with one behaviour changed."""

    def __init__(self, inner_target: str, **options):
        self.inner = build_method_from_cfg(OmegaConf.create({"_target_": inner_target, **options}))
        self.name = getattr(self.inner, "name", inner_target)

    def validate(self, scenario) -> None:
        self.inner.validate(scenario)


class Raising(_Wrapped):
    """Built and validated in the run's child like the method itself, then raises where it would plan."""

    def plan(self, scenario, *, seed: int):
        raise RuntimeError("raised on purpose by towerbench.harness.conformance.Raising")


class Hanging(_Wrapped):
    """Built and validated in the run's child like the method itself, then never returns."""

    def plan(self, scenario, *, seed: int):
        while True:
            time.sleep(60)


class NaNOutput(_Wrapped):
    def plan(self, scenario, *, seed: int):
        import dataclasses

        result = self.inner.plan(scenario, seed=seed)
        if result.trajectory is None:
            raise RuntimeError("the method gave no trajectory to put a NaN in")
        p = np.array(result.trajectory.p, float)
        p[0, p.shape[1] // 2, 0] = np.nan
        return dataclasses.replace(result, trajectory=dataclasses.replace(result.trajectory, p=p))


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] in (["-h"], ["--help"]):
        print(__doc__.strip())
        return 0
    print(f"check_method {' '.join(argv)}", flush=True)
    failed = 0
    for check in run_checks(argv):
        print(check, flush=True)
        failed += check.outcome == "FAIL"
    print("the method keeps the contract" if not failed else f"{failed} checks failed")
    return 0 if not failed else 1
