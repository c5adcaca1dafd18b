"""Hydra app: ``towerbench scenario=power_tower_2d4t method=stl seed=0`` (or ``python -m towerbench``).

A single run exits 0 when the plan passed every check, 3 when the run finished and wrote its
row but the plan is not a checked solution, 2 on bad input (nothing written), and 1 when the
run could not be written (a full disk; what was on disk is unchanged). Inside a
sweep (``-m`` or an experiment) bad input becomes a row with status ``error`` instead, and
the sweep goes on. A run already in ``runs_dir`` with the same config hash is not repeated
(``force=true`` repeats it) and exits as that run did. Runs live in
``runs_dir/<scenario>/<method>/seed<seed>-<config hash>`` (``towerbench.harness.rundir``).
"""

from __future__ import annotations

import os
import signal
import sys

os.environ.setdefault("OMP_NUM_THREADS", "1")  # MUMPS' threads only add system time on this size

import hydra  # noqa: E402
from hydra.core.hydra_config import HydraConfig  # noqa: E402
from hydra.types import RunMode  # noqa: E402
from omegaconf import DictConfig, OmegaConf  # noqa: E402

from towerbench.harness import limits, slurm  # noqa: E402
from towerbench.harness.config import CONF_DIR, ConfigError, check_top, config_hash, harness_of, run_dir_of  # noqa: E402
from towerbench.harness.isolate import Stopped, _stop, check_stopped, enable_forked_runs, stop_requested  # noqa: E402
from towerbench.harness.run import cached_row, error_row, run  # noqa: E402
from towerbench.harness.rows import summary  # noqa: E402
from towerbench.harness.sweep import cached_line, outcome  # noqa: E402
from towerbench.scenarios import ScenarioError  # noqa: E402


@hydra.main(version_base="1.3", config_path=CONF_DIR, config_name="config")
def app(cfg: DictConfig) -> dict:
    hc = HydraConfig.get()
    multirun = hc.mode == RunMode.MULTIRUN
    overrides = str(hc.job.override_dirname or "")
    try:
        check_top(cfg)
        chash = config_hash(cfg)
        run_dir = run_dir_of(cfg, chash)
        cfg, timeout_why = _within_slurm_job(cfg, hc)
        if not cfg.force:
            row = cached_row(run_dir, chash, harness_of(cfg).timeout_s)
            if row is not None:
                print(cached_line(row, run_dir))
                if not multirun and not row.get("success"):
                    sys.exit(3)
                return outcome(f"cached:{row['status']}", row)
        check_stopped()
        out = run(cfg, overrides=overrides, timeout_why=timeout_why)
    except (ScenarioError, ConfigError, ValueError, OverflowError, RecursionError) as e:
        check_stopped()  # a stop signal that landed inside a library's code can surface as any error: no row
        msg = str(e) if not isinstance(e, RecursionError) else "the config nests too deeply"
        if multirun:
            _, where = error_row(cfg, msg, overrides)
            print(f"towerbench: error (row written to {where}): {msg}", file=sys.stderr)
            return outcome("error", None)
        print(f"towerbench: error: {msg}", file=sys.stderr)
        sys.exit(2)
    except OSError as e:  # a full disk, a vanished directory: what was on disk is whole, this run is not written
        check_stopped()
        print(f"towerbench: error: the run could not be written ({e}); runs already on disk are unchanged",
              file=sys.stderr)
        if multirun:
            return outcome("error", None)
        sys.exit(1)
    row = out.row
    print(summary(row, out.run_dir), flush=True)
    if not out.kept:
        print(f"towerbench: this attempt ended {row['status']}; the completed run already at {out.run_dir} is kept",
              file=sys.stderr)
    if not multirun and not row.get("success"):
        sys.exit(3)
    return outcome(str(row["status"]), row)


def _within_slurm_job(cfg: DictConfig, hc) -> tuple[DictConfig, str]:
    """Inside a Slurm job, ``harness.timeout_s`` shrinks to what the job's time limit leaves (towerbench.harness.slurm).

    The run then ends as a ``timeout`` row before Slurm ends the job, instead of leaving no row.
    """
    h = harness_of(cfg)
    if not os.environ.get("SLURM_JOB_ID") or not h.isolate:
        return cfg, ""
    timeout, why = slurm.timeout_within_job(h.timeout_s,
                                            slurm.launcher_signal_lead_s(hc.get("launcher")),
                                            slurm.job_time_left_s())
    if not why:
        return cfg, ""
    return OmegaConf.merge(cfg, {"harness": {"timeout_s": timeout}}), why


_terminate = _stop  # SIGTERM: unwind like Ctrl-C, so children are killed and temp files removed


def main() -> None:
    """Entry point: Ctrl-C exits 130 and SIGTERM 143; files on disk are whole (atomic writes).

    ``--help`` and ``--version`` are towerbench's own (towerbench.harness.cli); Hydra's composition
    errors (a misspelt option or key) are one line with the nearest names, exit 2.
    """
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from towerbench.harness import cli

    args = sys.argv[1:]
    if any(a in ("-h", "--help") for a in args) or "--version" in args or "-V" in args:
        text = cli.help_text() if any(a in ("-h", "--help") for a in args) else cli.version_text()
        try:
            print(text, flush=True)
        except BrokenPipeError:  # towerbench --help | head: the reader had enough
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return
    signal.signal(signal.SIGTERM, _terminate)
    limits.install(exit_code=2)  # a config file too large, or an alias bomb: one line, exit 2, within seconds
    os.environ.setdefault("HYDRA_FULL_ERROR", "1")  # Hydra's errors reach us, to be told in one line
    from towerbench.suite import SuiteError

    try:
        sys.argv[1:] = cli.expand_suite(args)  # suite=DIR_OR_NAME: its instances, its folder searched
    except SuiteError as e:
        print(f"towerbench: error: {e}", file=sys.stderr)
        sys.exit(2)
    try:
        with cli.composed_once(sys.argv[1:]):
            app()
    except Stopped:
        _say_stopped()
        raise
    except BaseException as e:
        if stop_requested():  # the stop signal was raised inside Hydra's or OmegaConf's code and came out as another error
            _say_stopped()
            raise Stopped(stop_requested()) from None
        if isinstance(e, (HydraException, OmegaConfBaseException)):
            print(f"towerbench: error: {cli.explain(e, args)}", file=sys.stderr)
            sys.exit(2)
        if isinstance(e, KeyboardInterrupt):
            print("towerbench: interrupted; finished runs are kept, re-run to resume", file=sys.stderr)
            sys.exit(130)
        raise


def script() -> None:
    """The process entry (the ``towerbench`` command, ``python -m towerbench``): ``main()`` in a process that plans
    nothing itself, so each run's child is a fork of it (``towerbench.harness.isolate``), which has the
    interpreter and imports a fresh one would spend about a second and a half on."""
    enable_forked_runs()
    main()


def _say_stopped() -> None:
    print("towerbench: stopped by a signal; nothing of the unfinished run was written, finished runs are kept",
          file=sys.stderr)


if __name__ == "__main__":
    script()
