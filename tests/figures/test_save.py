"""atomic_save_figure writes what savefig writes, drawing a tight-laid-out figure once, not twice."""

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.layout_engine import PlaceHolderLayoutEngine  # noqa: E402

from towerbench.harness.io import atomic_save_figure  # noqa: E402


def _figure():
    fig, axs = plt.subplots(2, 2, figsize=(5, 4))
    for k, ax in enumerate(axs.flat):
        ax.plot(np.sin(np.linspace(0, 3 + k, 40)))
        ax.set_title(f"panel {k}")
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    return fig


def _draws(fig) -> list:
    calls = []
    draw = fig.draw

    def counted(renderer):
        calls.append(renderer)
        return draw(renderer)
    fig.draw = counted
    return calls


def test_a_tight_laid_out_figure_is_drawn_once_and_written_as_savefig_writes_it(tmp_path):
    plain = _figure()
    plain_draws = _draws(plain)
    buf = io.BytesIO()
    plain.savefig(buf, format="png", dpi=60)
    assert len(plain_draws) == 2  # savefig's own extra draw for the idle engine tight_layout leaves behind

    fig = _figure()
    engine = fig.get_layout_engine()
    assert isinstance(engine, PlaceHolderLayoutEngine)
    draws = _draws(fig)
    atomic_save_figure(tmp_path / "f.png", fig, dpi=60)
    assert len(draws) == 1
    assert (tmp_path / "f.png").read_bytes() == buf.getvalue()
    assert fig.get_layout_engine() is engine  # put back
    plt.close(plain)
    plt.close(fig)


def test_a_live_layout_engine_keeps_its_draw(tmp_path):
    fig, ax = plt.subplots(layout="constrained")
    ax.plot([0, 1], [1, 0])
    ax.set_title("constrained")
    draws = _draws(fig)
    atomic_save_figure(tmp_path / "c.png", fig, dpi=60)
    assert len(draws) == 2 and (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    plt.close(fig)
