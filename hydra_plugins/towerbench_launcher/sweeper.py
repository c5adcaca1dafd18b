"""Hydra's basic sweeper that launches only the runs a sweep does not have yet (``hydra/sweeper=towerbench``).

towerbench's config selects it (conf/hydra/sweeper/towerbench.yaml). The grid, batches and
``hydra.sweeper.params`` are the basic sweeper's; what it adds is in ``towerbench.harness.sweep``
(``survey_batch``, ``launch_missing``): a job whose run is already in runs_dir (the same config hash, whole and
re-judged) prints the line that run would print and is not handed to the launcher, and a batch is checked with one
compose per combination of group choices instead of one per job. ``hydra/sweeper=basic`` gives Hydra's own. It
lives in Hydra's ``hydra_plugins`` namespace because Hydra instantiates sweepers only from there.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.utils import JobReturn

from towerbench.harness.sweep import launch_missing, survey_batch


class _Launching:
    """The sweep's launcher, handed only the jobs that have no run yet."""

    def __init__(self, launcher, sweeper: "TowerbenchSweeper") -> None:
        self._launcher = launcher
        self._sweeper = sweeper

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        s = self._sweeper
        return launch_missing(self._launcher, s.surveyed, Path(s.config.hydra.sweep.dir), job_overrides,
                              initial_job_idx)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._launcher, name)


class TowerbenchSweeper(BasicSweeper):
    def __init__(self, max_batch_size: int | None = None, params: dict | None = None) -> None:
        super().__init__(max_batch_size=max_batch_size, params=params)
        self.surveyed: dict = {}  # the batch being launched: job overrides -> (config or exception, cached row)

    def setup(self, *, hydra_context, task_function, config) -> None:
        super().setup(hydra_context=hydra_context, task_function=task_function, config=config)
        self.launcher = _Launching(self.launcher, self)

    def validate_batch_is_legal(self, batch: Sequence[Sequence[str]]) -> None:
        self.surveyed = survey_batch(self.config, batch)
        failed = [job for job in batch if isinstance(self.surveyed[tuple(job)][0], Exception)]
        if failed:  # Hydra's own check raises the error a compose of that job gives
            super().validate_batch_is_legal(failed)
