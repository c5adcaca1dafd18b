"""Hydra callbacks for sweeps: what is cached before the sweep, progress as jobs end, statuses after.

Jobs may run in other processes (joblib, submitit), so progress goes through an append-only
file in the sweep directory: each job appends one JSON line when it ends. Each sweep has its
own file (``.sweep/<id>/``, the id passed to the jobs in ``TOWERBENCH_SWEEP_ID``), so two
sweeps into one runs_dir do not count each other's jobs.
"""

from __future__ import annotations

import json
import os
import time
from collections import Counter
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

SWEEP_ID = "TOWERBENCH_SWEEP_ID"


def _files(root: Path, sweep_id: str) -> tuple[Path, Path]:
    d = root / ".sweep" / sweep_id
    return d / "progress.jsonl", d / "start.json"


def _fmt(s: float) -> str:
    s = max(0.0, s)
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min"


def expand_jobs(config: DictConfig) -> list[list[str]]:
    """The override lists of every job of this multirun (basic-sweeper semantics)."""
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
    from hydra.core.override_parser.overrides_parser import OverridesParser

    node = config.hydra.sweeper.get("params")
    params = OmegaConf.to_container(node, resolve=False) if node is not None else {}
    task = list(config.hydra.overrides.task)
    given = {o.split("=", 1)[0].lstrip("+~") for o in task}
    ovr = [f"{k}={v}" for k, v in params.items() if k not in given] + task
    parsed = OverridesParser.create().parse_overrides(ovr)
    return [job for batch in BasicSweeper.split_arguments(parsed, None) for job in batch]


def job_configs(config: DictConfig, jobs: list[list[str]], extra: list[str] = ()):
    """Each job's config as ``hydra.compose(overrides=[*job, *extra])`` composes it, in order; an exception in
    place of a config that does not compose.

    A compose (about a quarter of a second) builds the defaults list from the group choices and then applies
    the value overrides (``ConfigLoaderImpl._apply_overrides_to_config``). Jobs that differ only in values (a
    sweep over seeds, ``method.tol=...``) share the first part: each combination of group choices is composed
    once, and each job's values applied to a copy, by the function compose applies them with. A value override
    here is one of a dotted key (``scenario.params.T=45``) or of a top-level key that is a plain value in the
    sweep's config (``seed=3``), neither of Hydra's nodes nor a package (``@``) or group path (``/``).
    """
    import copy

    from hydra import compose
    from hydra._internal.config_loader_impl import ConfigLoaderImpl
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parser = OverridesParser.create()

    def is_value(o) -> bool:
        key = o.key_or_group
        if key.startswith("hydra") or "/" in key or o.package is not None:
            return False
        return "." in key or (key in config and not OmegaConf.is_config(config.get(key)))

    bases: dict[tuple, Any] = {}
    for job in jobs:
        try:
            parsed = parser.parse_overrides(list(job))
            groups = tuple(o.input_line for o in parsed if not is_value(o))
            if groups not in bases:
                try:
                    bases[groups] = compose(config_name="config", overrides=[*groups, *extra])
                except Exception as e:  # noqa: BLE001 - every job of these choices fails so
                    bases[groups] = e
            if isinstance(bases[groups], Exception):
                yield bases[groups]
                continue
            cfg = copy.deepcopy(bases[groups])
            ConfigLoaderImpl._apply_overrides_to_config([o for o in parsed if is_value(o)], cfg)
            yield cfg
        except Exception as e:  # noqa: BLE001 - the job says why when it runs
            yield e


def _search(config: DictConfig) -> list[str]:
    """The command line's ``hydra.searchpath`` overrides (a planner or scenario of one's own): they compose here too."""
    return [o for o in config.hydra.overrides.hydra if o.split("=", 1)[0].lstrip("+~") == "hydra.searchpath"]


def survey(config: DictConfig, jobs: list[list[str]]):
    """Each job's ``(config or exception, cached row or None)``: its config as ``job_configs`` composes it, and the
    saved row a run of that config would reuse (``cached_row``: whole, same hash, not to be retried)."""
    from towerbench.harness.config import check_top, config_hash, harness_of, run_dir_of
    from towerbench.harness.run import cached_row

    for cfg in job_configs(config, jobs, _search(config)):
        row = None
        if not isinstance(cfg, Exception):  # a job whose config does not compose will say why when it runs
            try:
                check_top(cfg)
                chash = config_hash(cfg)
                if not cfg.get("force"):
                    row = cached_row(run_dir_of(cfg, chash), chash, harness_of(cfg).timeout_s)
            except Exception:  # nor one whose values do not build
                row = None
        yield cfg, row


# the opening count's survey, for the sweeper to launch from (one compose and one re-judged run per job, not two):
# job key -> (config or exception, cached row or None)
_SURVEYED: dict[frozenset, tuple] = {}


def job_key(job) -> frozenset | None:
    """A job's overrides as a set, or None when a key comes twice (then their order matters)."""
    keys = [o.split("=", 1)[0] for o in job]
    return frozenset(job) if len(set(keys)) == len(keys) else None


def count_cached(config: DictConfig, jobs: list[list[str]]) -> tuple[int, int]:
    _SURVEYED.clear()
    cached = 0
    for job, found in zip(jobs, survey(config, jobs)):
        cached += found[1] is not None
        if (key := job_key(job)) is not None:
            _SURVEYED[key] = found
    return cached, len(jobs) - cached


def cached_line(row: dict, run_dir) -> str:
    """What a run prints when it finds itself already done."""
    return (f"cached (same config, force=true to repeat): {row['status']}"
            f"{'' if row.get('success') else ' (not a checked solution)'} -> {run_dir}")


def outcome(status: str, row: dict | None) -> dict:
    """A job's return value, which the sweep's closing line counts: its status, success and failed checks."""
    from towerbench.metrics.checks import failed_checks

    row = row or {}
    return {"status": status, "success": bool(row.get("success")), "failed": failed_checks(row)}


def record(root: Path, value: dict) -> None:
    """One ended job in this sweep's progress file, and the ``[done/total] elapsed, ETA`` line."""
    progress, start_f = _files(root, os.environ[SWEEP_ID])
    line = json.dumps({**value, "t": time.time()}) + "\n"
    fd = os.open(progress, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, line.encode())
    finally:
        os.close(fd)
    start = json.loads(start_f.read_text())
    done = [json.loads(x) for x in progress.read_text().splitlines() if x.strip()]
    ran = [d for d in done if not d["status"].startswith("cached")]
    elapsed = time.time() - start["t0"]
    total, to_run = start["total"], start["total"] - start["cached"]
    eta = elapsed / len(ran) * max(0, to_run - len(ran)) if ran else float("nan")
    eta_s = _fmt(eta) if ran else "n/a"
    print(f"[{len(done)}/{total or '?'}] elapsed {_fmt(elapsed)}, ETA {eta_s}", flush=True)


def survey_batch(config: DictConfig, batch) -> dict:
    """Each job of ``batch`` (by its overrides) as ``survey`` finds it: from the opening count, or surveyed now.

    For ``hydra/sweeper=towerbench`` (``hydra_plugins.towerbench_launcher.sweeper``), which checks a batch with it
    (one compose per combination of group choices, where Hydra's basic sweeper composes every job once more before
    its launcher composes it again) and launches from it (``launch_missing``)."""
    found = {tuple(job): _SURVEYED.pop(key) for job in batch if (key := job_key(job)) in _SURVEYED}
    rest = [list(job) for job in batch if tuple(job) not in found]
    found.update({tuple(job): f for job, f in zip(rest, survey(config, rest))})
    return found


def launch_missing(launcher, surveyed: dict, root: Path, batch, initial_job_idx: int):
    """``launcher.launch`` for the jobs of ``batch`` without a run on disk; each of the others prints the line its
    run would print and counts as ended, so a resumed sweep starts no worker process, and submits no Slurm job,
    for the runs it already has."""
    from towerbench.harness.config import run_dir_of

    todo = []
    for job in batch:
        cfg, row = surveyed.get(tuple(job), (None, None))
        if row is None:
            todo.append(job)
            continue
        print(cached_line(row, run_dir_of(cfg, row["config_hash"])), flush=True)
        if SWEEP_ID in os.environ:  # the sweep's progress callback is configured
            try:
                record(root, outcome(f"cached:{row['status']}", row))
            except Exception:  # progress is a courtesy
                pass
    return launcher.launch(todo, initial_job_idx=initial_job_idx) if todo else []


class SweepProgress(Callback):
    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        import secrets
        import sys

        from towerbench.harness.config import ConfigError
        from towerbench.harness.run import prepare_runs_dir

        root = Path(config.hydra.sweep.dir)
        try:
            prepare_runs_dir(config)
        except ConfigError as e:  # before Hydra's launcher tries to write into it
            print(f"towerbench: error: {e}", file=sys.stderr)
            sys.exit(2)
        os.environ[SWEEP_ID] = f"{time.strftime('%Y%m%dT%H%M%S')}-{os.getpid()}-{secrets.token_hex(3)}"
        self.sweep_id = os.environ[SWEEP_ID]
        progress, start = _files(root, self.sweep_id)
        try:
            jobs = expand_jobs(config)
            cached, to_run = count_cached(config, jobs)
            print(f"sweep: {len(jobs)} runs: {cached} cached, {to_run} to run -> {root}", flush=True)
        except Exception as e:  # progress is a courtesy; never stop a sweep for it
            jobs, cached, to_run = [], 0, 0
            print(f"sweep: could not pre-count the jobs ({type(e).__name__}: {e})", flush=True)
        progress.parent.mkdir(parents=True, exist_ok=True)
        progress.write_text("")
        start.write_text(json.dumps({"t0": time.time(), "total": len(jobs), "cached": cached}))

    def on_job_end(self, config: DictConfig, job_return: Any, **kwargs: Any) -> None:
        from hydra.core.hydra_config import HydraConfig
        from hydra.types import RunMode

        try:
            if HydraConfig.get().mode != RunMode.MULTIRUN:
                return
            try:
                value = job_return.return_value
            except Exception as e:  # the job raised: Hydra keeps the exception
                value = {"status": f"crashed:{type(e).__name__}", "success": False, "failed": ["no plan"]}
            if not isinstance(value, dict):
                value = {"status": str(value), "success": False, "failed": ["no plan"]}
            record(Path(HydraConfig.get().sweep.dir), value)
        except Exception:
            pass

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        root = Path(config.hydra.sweep.dir)
        try:
            progress, _ = _files(root, getattr(self, "sweep_id", os.environ.get(SWEEP_ID, "")))
            done = [json.loads(x) for x in progress.read_text().splitlines() if x.strip()]
        except OSError:
            done = []
        print(closing_line(done), flush=True)


def closing_line(done: list[dict]) -> str:
    """``sweep finished: 6 runs: 4 successes, 2 not solutions (separated 1, no plan 1); statuses: 6 solved``."""
    if not done:
        return "sweep finished: 0 runs"
    ok = sum(bool(d.get("success")) for d in done)
    why = Counter(c for d in done if not d.get("success") for c in d.get("failed") or ["no plan"])
    statuses = ", ".join(f"{n} {k}" for k, n in sorted(Counter(d["status"] for d in done).items()))
    failed = f", {len(done) - ok} not {'a solution' if len(done) - ok == 1 else 'solutions'}" if ok < len(done) else ""
    if why:
        failed += " (" + ", ".join(f"{k} {n}" for k, n in sorted(why.items(), key=lambda kv: (-kv[1], kv[0]))) + ")"
    return (f"sweep finished: {len(done)} runs: {ok} {'success' if ok == 1 else 'successes'}{failed}; "
            f"statuses: {statuses}")
