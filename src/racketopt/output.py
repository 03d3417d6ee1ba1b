"""Result files: atomic writes and the record of how a result was made.

Every file is written to a temporary name in the same folder and moved into place with
``os.replace``, so an interrupted run never leaves a half-written file that looks complete.
"""

from __future__ import annotations

import csv
import datetime as _dt
import io
import json
import os
import platform
import sys
import tempfile
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np


def _atomic_write_bytes(path: Path, data: bytes) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600 files; results are for everyone
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def _plain(obj: Any):
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        value = float(obj)
        return value if np.isfinite(value) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    return obj


def write_json(path, data: Any) -> Path:
    """Write ``data`` as indented JSON (numpy values converted; nan/inf become null)."""
    text = json.dumps(_plain(data), indent=2, allow_nan=False)
    return _atomic_write_bytes(Path(path), (text + "\n").encode())


def write_csv(path, columns: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    """Write a CSV table with a header row."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([f"{v:.10g}" if isinstance(v, (float, np.floating)) else v for v in row])
    return _atomic_write_bytes(Path(path), buf.getvalue().encode())


def write_columns(path, table: dict[str, np.ndarray]) -> Path:
    """Write equal-length arrays as CSV columns named by the keys."""
    names = list(table)
    arrays = [np.asarray(table[n]) for n in names]
    return write_csv(path, names, zip(*arrays))


def write_text(path, text: str) -> Path:
    """Write a text file atomically."""
    return _atomic_write_bytes(Path(path), text.encode())


def write_bytes(path, data: bytes) -> Path:
    """Write bytes (e.g. a rendered PNG) atomically."""
    return _atomic_write_bytes(Path(path), data)


def save_figure(fig, path, dpi: int = 130) -> Path:
    """Save a matplotlib figure as PNG atomically and close it."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return _atomic_write_bytes(Path(path), buf.getvalue())


def versions() -> dict[str, str]:
    """Versions of racketopt and the libraries that made a result."""
    import casadi
    import matplotlib
    import yaml

    from . import __version__

    return {"racketopt": __version__, "casadi": casadi.__version__, "numpy": np.__version__,
            "matplotlib": matplotlib.__version__, "pyyaml": yaml.__version__,
            "python": platform.python_version()}


def provenance(cfg=None, **extra) -> dict:
    """How a result was made: formulation, contact law, tolerances, versions, config, command."""
    record: dict[str, Any] = {
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "command": " ".join([Path(sys.argv[0]).name] + sys.argv[1:]),
        "versions": versions(),
    }
    if cfg is not None:
        record.update({
            "config_name": cfg.name,
            "config_source": cfg.source,
            "formulation": cfg.spec.formulation,
            "contact": cfg.spec.contact,
            "simulation": cfg.settings.as_dict(),
            "config": cfg.raw,
        })
    record.update(extra)
    return record
