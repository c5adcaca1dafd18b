"""A Hydra callback for the tests: each job a launcher starts appends its overrides to $TOWERBENCH_TEST_LAUNCH_LOG."""

import os

from hydra.experimental.callback import Callback


class LaunchLog(Callback):
    def on_job_start(self, config, **kwargs) -> None:
        from hydra.core.hydra_config import HydraConfig

        with open(os.environ["TOWERBENCH_TEST_LAUNCH_LOG"], "a") as f:
            f.write(" ".join(HydraConfig.get().overrides.task) + "\n")
