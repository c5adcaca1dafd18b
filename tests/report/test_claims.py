"""Issue 12: the README's result numbers come from runs.csv, through towerbench.claims."""

import pandas as pd

from conftest import ROOT
from towerbench.report.claims import BEGIN, END, compute, load, readme_block


def test_committed_claims_are_what_the_committed_rows_say():
    text = compute(*load(ROOT / "results"))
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
    assert cells[3] == "20 [15, 30]" and cells[7] == "-1.000"
    assert cells[4] == "seed 3: 40 s, +0.200"  # the slowest replicate, named with its robustness
    assert "ours is a checked solution in 2 of 3 replicates on power_tower_4d8t" in text
    assert "names no scenario; the table sets it beside power_tower_2d4t" in text  # the paper's 8 s is not 4d8t's


def test_provenance_names_the_commits_and_an_install_as_an_install():
    base = {"scenario": "power_tower_2d4t", "method": "stl", "overrides": "", "status": "solved", "success": True,
            "runtime_s": 1.0, "robustness": 0.9}
    git = [dict(base, seed=s, trajectory_sha256=str(s), git_sha=f"{s}" * 40, git_dirty=d)
           for s, d in ((1, False), (2, True))]
    wheel = [dict(base, seed=9, trajectory_sha256="9", git_sha="unknown", git_dirty=None, v_towerbench="0.1.0")]
    assert "The 1 rows were made at commit `111111111111`, every one from a clean tree." in compute(
        pd.DataFrame(git[:1]))
    assert "made at commits `111111111111`, `222222222222`, NOT all from a clean tree." in compute(pd.DataFrame(git))
    text = compute(pd.DataFrame(wheel))
    assert "The 1 rows were made by an installed towerbench, not a git checkout (version 0.1.0): they name no " \
           "commit." in text and "clean tree" not in text
    both = compute(pd.DataFrame(git[:1] + wheel))
    assert "The 1 rows of a git checkout were made at commit `111111111111`, every one from a clean tree. The 1 " \
           "rows of an install were made by an installed towerbench" in both


def test_a_slow_seed_is_named_as_a_tail_and_milp_rows_state_their_gap_and_checked_incumbents():
    base = {"scenario": "power_tower_2d4t", "method": "stl", "overrides": "", "status": "solved", "success": True}
    rows = [dict(base, seed=s, runtime_s=t, robustness=r, trajectory_sha256=str(s))
            for s, t, r in ((0, 1.0, 0.99), (1, 1.2, 0.98), (2, 0.9, 0.99), (3, 9.0, 0.5))]
    checks = {c: True for c in ("stl_satisfied", "collision_free", "in_workspace", "separated", "within_bounds",
                                "consistent")}
    milp = {"scenario": "power_tower_2d4t", "method": "stl_milp", "overrides": "", "p_method_mip_rel_gap": 1e-3}
    rows += [dict(milp, seed=0, status="timeout", solver_status="Time limit reached", success=False, runtime_s=300,
                  robustness=0.3, solver_robustness=0.4, mip_gap=0.5, trajectory_sha256="m0", **checks),
             dict(milp, seed=1, status="timeout", solver_status="Time limit reached", success=False, runtime_s=300,
                  robustness=-0.3, solver_robustness=0.4, mip_gap=0.6, trajectory_sha256="m1",
                  **dict(checks, stl_satisfied=False)),
             dict(milp, seed=2, status="solved", solver_status="Optimal", success=True, runtime_s=100,
                  robustness=0.9999995, solver_robustness=1.0, mip_gap=2e-4, trajectory_sha256="m2", **checks)]
    text = compute(pd.DataFrame(rows))
    # seed 3 takes 9 s against a median of 1.1 s (over 3x): named, with its robustness
    assert "A tail: on power_tower_2d4t, stl's seed 3 takes 9 s, 8.2x the median of 1.1 s, and ends at exact " \
           "robustness +0.500" in text
    line = next(x for x in text.splitlines() if x.startswith("| power_tower_2d4t | stl_milp |"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[7] == "Optimal (gap 2.0e-04); Time limit reached"
    assert cells[8] == "1 of 2"  # seed 0's incumbent passes every check, seed 1's does not
    assert "exact robustness is below the MILP's rho by up to 5.0e-07 m" in text
    # the proven optimum (seed 2's rho, its bound rho (1 + gap)) against stl's median exact robustness (0.985)
    assert "stl_milp proves the optimum of its restricted problem in 1 of 3 row(s): +1.0000 (no plan of that " \
           "problem above +1.0002, its dual bound). stl's median exact robustness is +0.9850, -1.5e-02 from it." in text
    # without a slow seed, the claims say so
    assert "No slowest seed takes over 3x its median" in compute(pd.DataFrame(rows[:3]))


def test_seeded_pairs_give_shares_a_paired_interval_and_a_verdict():
    def row(seed, on, ok, r, trig=0):
        return {"scenario": "power_tower_2d4t", "method": "stl", "seed": seed, "flight": "random_pushes",
                "flight_status": "flown", "p_flight_replanner_enabled": on, "flown_success": ok,
                "flown_robustness": r, "n_triggers": trig, "n_replanned": trig, "git_sha": "abc", "git_dirty": False}

    # the controller alone fails seed 2; the replanner recovers it and loses nothing
    rows = [row(s, False, s != 2, r) for s, r in ((0, 0.5), (1, 0.4), (2, -0.2), (3, 0.6))]
    rows += [row(s, True, True, r, 2) for s, r in ((0, 0.5), (1, 0.45), (2, 0.1), (3, 0.6))]
    main = pd.DataFrame([{"scenario": "x", "method": "stl", "seed": 0, "status": "solved", "success": True,
                          "runtime_s": 1.0, "robustness": 1.0, "trajectory_sha256": "t"}])
    text = compute(main, pd.DataFrame(rows))
    line = next(x for x in text.splitlines()
                if x.startswith("| power_tower_2d4t | stl | random_pushes | accept=always, no hold | 4 |"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[5:7] == ["4/4", "3/4"]  # satisfied on, off
    assert cells[9].startswith("+0.025 [")  # median of (0, 0.05, 0.3, 0): 0.025
    assert cells[10] == "2 / 2 / 0" and cells[11] == "1 / 0" and cells[12] == "8"
    assert ("It recovered 1 of the 1 flights the controller alone failed and raised the flown robustness in 1 of "
            "them (median difference +0.300 m there), as the paper claims.") in text
    # recovered two, lost one the controller alone kept: the sentence says both
    mixed = [row(s, False, r > 0, r) for s, r in ((0, 0.5), (1, -0.1), (2, -0.2), (3, 0.6))]
    mixed += [row(s, True, r > 0, r, 2) for s, r in ((0, 0.5), (1, 0.3), (2, 0.1), (3, -0.05))]
    text3 = compute(main, pd.DataFrame(mixed))
    assert ("It recovered 2 of the 2 flights the controller alone failed and raised the flown robustness in 2 of "
            "them (median difference +0.350 m there), as the paper claims; it lost 1 flight(s) the controller "
            "alone kept.") in text3
    # another disturbance family is a pair of its own, never mixed with the pushes' seeds
    drops = [dict(r, flight="random_dropouts", flown_success=True) for r in rows]
    text2 = compute(main, pd.DataFrame(rows + drops))
    assert "| power_tower_2d4t | stl | random_dropouts | accept=always, no hold | 4 | 4/4 | 4/4 |" in text2
    assert "with link dropouts (`flight=random_dropouts`)" in text2 and "never failed on these link dropouts" in text2
    # the same pairs where the replanner made things worse: said plainly, among the disagreements
    worse = [dict(r, flown_robustness=r["flown_robustness"] - 0.3, flown_success=r["flown_robustness"] > 0.3)
             if r["p_flight_replanner_enabled"] else r for r in rows]
    text = compute(main, pd.DataFrame(worse))
    disagree = text.split("## Where our data disagree with the paper")[1].split("## Where they agree")[0]
    assert "the paper's claim that replanning recovers the mission does not hold" in disagree
