"""The fleet-scaling figure's fit (paper_figs.fig_scaling): the exponent of time against drones, over the successes."""

import numpy as np
import pandas as pd
import pytest

from paper_figs.fig_scaling import fitted_exponent, make


def _rows(sizes, times, success):
    return pd.DataFrame({"drones": sizes, "targets": [2 * n for n in sizes], "total_s": times,
                         "build_s": [t / 3 for t in times], "solve_s": [2 * t / 3 for t in times],
                         "success": success, "status": ["solved" if s else "timeout" for s in success],
                         "message": ""})


def test_the_exponent_of_a_power_law_is_found_and_failures_and_one_drone_are_left_out():
    sizes = [1, 2, 4, 8, 16, 32]
    times = [5.0] + [0.3 * n**1.5 for n in sizes[1:-1]] + [900.0]  # 1 drone: start-up; 32: a timeout
    df = _rows(sizes, times, [True] * 5 + [False])
    b, a, lo, hi = fitted_exponent(df)
    assert b == pytest.approx(1.5) and a == pytest.approx(0.3) and (lo, hi) == (2, 16)
    assert fitted_exponent(df, "build_s")[0] == pytest.approx(1.5)
    assert fitted_exponent(_rows([1, 2, 4], [1.0, 2.0, 3.0], [True, True, False])) is None  # one size left
    fig = make(df)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("2-16 drones: plan() ~ n^1.50" in t for t in labels), labels
    assert any("not a solution" in t for t in labels)
    np.testing.assert_allclose(fig.axes[0].lines[-1].get_ydata()[-1], 0.3 * 16**1.5)  # the fit spans the fitted sizes
