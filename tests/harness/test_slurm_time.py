"""The run's timeout inside a Slurm job (towerbench.harness.slurm), without a cluster."""

import pytest

from towerbench.harness import slurm


@pytest.mark.parametrize("text, seconds", [("0:59", 59.0), ("1:00:00", 3600.0), ("2-03:04:05", 183845.0),
                                           ("UNLIMITED", None), ("NOT_SET", None)])
def test_squeue_time_left_is_read_in_every_layout(text, seconds):
    assert slurm.parse_time_left(text) == seconds


def test_an_unknown_time_left_is_an_error_that_quotes_it():
    with pytest.raises(ValueError, match="'soon'"):
        slurm.parse_time_left("soon")


def test_the_job_limit_shrinks_the_timeout_only_when_it_leaves_less():
    assert slurm.timeout_within_job(3600.0, 60.0, None) == (3600.0, "")  # not in a job, or no limit
    assert slurm.timeout_within_job(100.0, 60.0, 3600.0) == (100.0, "")  # the job has time to spare
    timeout, why = slurm.timeout_within_job(3600.0, 60.0, 1800.0)
    assert timeout == 1800.0 - 60.0 - slurm.SIGNAL_EARLY_S - slurm.MARGIN_S
    assert "1800 s left" in why and "signal lead of 60 s" in why
    timeout, why = slurm.timeout_within_job(3600.0, 0.0, 1800.0)  # no warning signal: no early delivery either
    assert timeout == 1800.0 - slurm.MARGIN_S and "signal" not in why
    assert slurm.timeout_within_job(3600.0, 60.0, 30.0)[0] == 1.0  # no time left: the run is a timeout at once


def test_the_signal_lead_comes_from_a_launcher_that_asks_for_a_signal():
    for target in ("hydra_plugins.hydra_submitit_launcher.submitit_launcher.SlurmLauncher",
                   "hydra_plugins.towerbench_launcher.slurm.SlurmLauncher"):
        assert slurm.launcher_signal_lead_s({"_target_": target, "signal_delay_s": 60}) == 60.0
    assert slurm.launcher_signal_lead_s({"_target_": "hydra_plugins.hydra_joblib_launcher.JoblibLauncher"}) == 0.0
    assert slurm.launcher_signal_lead_s(None) == 0.0
