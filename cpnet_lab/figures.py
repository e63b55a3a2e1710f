"""The single figure and table exporter of the series.

Every figure a notebook exports goes through :func:`save`, every table through
:func:`save_table`, every animation through :func:`save_animation`.  Files land
in :func:`cpnet_lab.paths.figures_dir` and are byte-for-byte reproducible:
metadata that would carry a date or a software version is stripped, so
rerunning a notebook leaves ``git status figures/`` clean.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Iterable

import matplotlib

from cpnet_lab import paths
from cpnet_lab.errors import InputError

__all__ = ["save", "save_table", "save_animation", "style", "DPI", "FORMATS"]

#: Raster resolution of exported PNG files, dots per inch.
DPI = 150
#: Formats written by :func:`save` by default.
FORMATS = ("png", "pdf")

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_\-]*$")
_METADATA = {
    "png": {"Software": None},
    "pdf": {"Creator": None, "Producer": None, "CreationDate": None, "ModDate": None},
    "svg": {"Creator": None, "Date": None},
}


def _check_name(name: str) -> str:
    if not isinstance(name, str) or not _NAME.match(name):
        raise InputError(
            f"figure name {name!r} must be letters, digits, '_' or '-' (no path, no extension)"
        )
    return name


def style() -> dict:
    """Return the rcParams every exported figure uses (fixed fonts and hash salt)."""
    return {
        "svg.hashsalt": "cpnet_lab",
        "pdf.fonttype": 42,
        "font.family": "DejaVu Sans",
        "figure.dpi": 100,
        "savefig.dpi": DPI,
    }


def save(fig, name: str, formats: Iterable[str] = FORMATS, directory: Path | None = None) -> list[Path]:
    """Export a matplotlib figure as ``<name>.png`` and ``<name>.pdf``.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to write.
    name : str
        File stem, e.g. ``"fig1_arm_model"``; letters, digits, ``_`` and ``-``.
    formats : iterable of str, optional
        Any of ``"png"``, ``"pdf"``, ``"svg"``.  Default ``("png", "pdf")``.
    directory : pathlib.Path, optional
        Target directory; default :func:`cpnet_lab.paths.figures_dir`.

    Returns
    -------
    list of pathlib.Path
        The files written, in the order of ``formats``.

    Raises
    ------
    InputError
        For an invalid name, an unknown format or an object that is not a figure.
    """
    from matplotlib.figure import Figure

    _check_name(name)
    if not isinstance(fig, Figure):
        raise InputError(f"save() needs a matplotlib Figure for {name!r}, got {type(fig).__name__}")
    formats = tuple(formats)
    unknown = [f for f in formats if f not in _METADATA]
    if unknown or not formats:
        raise InputError(f"unknown figure format(s) {unknown or formats!r}; use png, pdf or svg")
    out_dir = paths.ensure_dir(directory or paths.figures_dir())
    written = []
    with matplotlib.rc_context(style()):
        for fmt in formats:
            target = out_dir / f"{name}.{fmt}"
            fig.savefig(target, format=fmt, metadata=_METADATA[fmt], dpi=DPI)
            written.append(target)
    return written


def save_table(table, name: str, latex: bool = False, float_format: str = "%.6g",
               directory: Path | None = None) -> list[Path]:
    """Export a pandas DataFrame as ``<name>.csv`` (and ``<name>.tex``).

    Parameters
    ----------
    table : pandas.DataFrame
        The table; its index is written when it is named or not a RangeIndex.
    name : str
        File stem, e.g. ``"table2_cpt"``.
    latex : bool, optional
        Also write a LaTeX ``tabular`` to ``<name>.tex``.
    float_format : str, optional
        printf-style format for floats, fixed so the files are reproducible.
    directory : pathlib.Path, optional
        Target directory; default :func:`cpnet_lab.paths.figures_dir`.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    import pandas as pd

    _check_name(name)
    if not isinstance(table, pd.DataFrame):
        raise InputError(f"save_table() needs a pandas DataFrame for {name!r}, got {type(table).__name__}")
    out_dir = paths.ensure_dir(directory or paths.figures_dir())
    keep_index = table.index.name is not None or not isinstance(table.index, pd.RangeIndex)
    csv = out_dir / f"{name}.csv"
    table.to_csv(csv, index=keep_index, float_format=float_format, lineterminator="\n")
    written = [csv]
    if latex:
        tex = out_dir / f"{name}.tex"
        body = table.to_latex(index=keep_index, float_format=lambda v: float_format % v)
        tex.write_text(body, encoding="utf-8")
        written.append(tex)
    return written


def save_animation(animation, name: str, fps: int = 20, directory: Path | None = None) -> Path:
    """Export a :class:`matplotlib.animation.Animation` as ``<name>.gif`` (Pillow writer).

    Parameters
    ----------
    animation : matplotlib.animation.Animation
        The animation to render.
    name : str
        File stem, e.g. ``"ik_replay"``.
    fps : int, optional
        Frames per second of the GIF, 1 to 100.
    directory : pathlib.Path, optional
        Target directory; default :func:`cpnet_lab.paths.figures_dir`.

    Returns
    -------
    pathlib.Path
        The GIF written.
    """
    from matplotlib.animation import Animation, PillowWriter

    _check_name(name)
    if not isinstance(animation, Animation):
        raise InputError(f"save_animation() needs a matplotlib Animation for {name!r}")
    if not (1 <= int(fps) <= 100):
        raise InputError(f"fps must be between 1 and 100, got {fps}")
    out_dir = paths.ensure_dir(directory or paths.figures_dir())
    target = out_dir / f"{name}.gif"
    with matplotlib.rc_context(style()):
        animation.save(target, writer=PillowWriter(fps=int(fps)), dpi=80)
    return target
