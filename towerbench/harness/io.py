"""Atomic file writes: a temporary file in the same directory, then a rename."""

from __future__ import annotations

import errno
import io
import json
import math
import os
import tempfile
from pathlib import Path


def ensure_dir(folder: str | Path) -> Path:
    """``folder``, created with its parents; an OSError naming the file that stands in the way, if one does."""
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        blocker = next((p for p in (folder, *folder.parents) if p.exists() and not p.is_dir()), folder)
        raise NotADirectoryError(errno.ENOTDIR, f"cannot write into {folder}: {blocker} is a file, not a folder") \
            from None
    return folder


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never a part."""
    path = Path(path)
    ensure_dir(path.parent)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; results are meant to be read
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def atomic_write_text(path: str | Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


def _clean(x):
    """NaN and inf are not JSON: write them as null (read back as NaN)."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    return x


def atomic_write_json(path: str | Path, obj) -> None:
    atomic_write_text(path, json.dumps(_clean(obj), indent=2) + "\n")


def atomic_save_figure(path: str | Path, fig, **savefig_kw) -> None:
    """Save a matplotlib figure atomically, in the format of the file's suffix.

    A figure laid out once by ``fig.tight_layout()`` keeps an idle placeholder as its layout engine, and for any
    layout engine savefig draws the whole figure once more before the real draw (for a live layout to act on):
    about a fifth of a 3x3 figure's save (0.40-0.45 s against 0.51 s), for nothing, as the placeholder does
    nothing. It is set aside for the save (the same bytes are written) and put back."""
    import matplotlib as mpl
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    engine = fig.get_layout_engine()
    # None removes the engine unless the rc settings ask for one (then it stays, and so does the extra draw)
    idle = isinstance(engine, PlaceHolderLayoutEngine) and not (mpl.rcParams["figure.autolayout"]
                                                                 or mpl.rcParams["figure.constrained_layout.use"])
    if idle:
        fig.set_layout_engine(None)
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=Path(path).suffix.lstrip(".") or "png", **savefig_kw)
    finally:
        if idle:
            fig.set_layout_engine(engine)
    atomic_write_bytes(path, buf.getvalue())
