"""Issue 12: the README's result numbers come from runs.csv, through towerbench.claims."""

import pandas as pd

from conftest import ROOT
from towerbench.report.claims import BEGIN, END, compute, readme_block


def test_committed_claims_are_what_the_committed_rows_say():
    text = compute(pd.read_csv(ROOT / "results" / "runs.csv"))
    assert (ROOT / "results" / "claims.md").read_text() == text
    readme = (ROOT / "README.md").read_text()
    assert readme.count(BEGIN) == 1 and readme.count(END) == 1
    assert readme_block(text) in readme  # every quoted number, as computed


def test_claims_count_replicates_and_state_disagreements():
    base = {"scenario": "power_tower_4d8t", "method": "rrtstar", "overrides": "", "status": "solved"}
    rows = [dict(base, seed=s, success=ok, runtime_s=t, robustness=r, trajectory_sha256=h)
            for s, ok, t, r, h in ((0, True, 10.0, 0.5, "a"), (1, False, 20.0, -1.0, "b"), (2, False, 30.0, -1.0, "b"),
                                   (3, True, 40.0, 0.2, "c"))]
    text = compute(pd.DataFrame(rows))
    line = next(x for x in text.splitlines() if x.startswith("| power_tower_4d8t | rrtstar |"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[2] == "2/3"  # seeds 1 and 2 planned the same trajectory: one sample
    assert cells[3] == "20 [15, 30]" and cells[6] == "-1.000"
    assert "ours is a checked solution in 2 of 3 replicates on power_tower_4d8t" in text
