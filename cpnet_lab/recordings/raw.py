"""The recordings of ``data/raw/`` (synthetic; written only by ``scripts/make_raw_data.py``).

:func:`raw_recording` gives the path of one of them and :func:`raw_notice`
the README's statement of where they come from.  Both say what is missing,
and how to get it back, when the data folder (``CPNET_LAB_DATA``) holds no
recordings.
"""

from __future__ import annotations

import os
from pathlib import Path

from cpnet_lab import paths
from cpnet_lab.errors import InputError, RecordingError

__all__ = ["raw_recording", "raw_notice"]


def _missing(what: Path) -> RecordingError:
    moved = os.environ.get("CPNET_LAB_DATA")
    where = (f"CPNET_LAB_DATA={moved!r} names a data folder without it; unset CPNET_LAB_DATA or copy "
             "data/raw/ of the checkout there" if moved else
             "restore data/raw/ from the repository or run `python scripts/make_raw_data.py`")
    return RecordingError(f"{what}: not found — {where}")


def raw_recording(stem: str, suffix: str = ".json") -> Path:
    """Path of the recording ``data/raw/<stem><suffix>``.

    Parameters
    ----------
    stem : str
        File name without suffix, e.g. ``"fig4_T1"``.
    suffix : str, optional
        File suffix (default ``".json"``).

    Returns
    -------
    pathlib.Path
        An existing file.

    Raises
    ------
    InputError
        ``stem`` is not a plain file name.
    RecordingError
        The file does not exist; the message names it and ``CPNET_LAB_DATA``.

    Examples
    --------
    >>> raw_recording("fig4_T1").name
    'fig4_T1.json'
    """
    if not isinstance(stem, str) or not stem or Path(stem).name != stem or stem in (".", ".."):
        raise InputError(f"recording stem must be a file name without folders, e.g. 'fig4_T1', got {stem!r}")
    if not isinstance(suffix, str):
        raise InputError(f"suffix must be a str such as '.json', got {suffix!r}")
    path = paths.raw_dir() / f"{stem}{suffix}"
    if not path.is_file():
        raise _missing(path)
    return path


def raw_notice() -> str:
    """The first sentence block of ``data/raw/README.md``: that the recordings are synthetic.

    Returns
    -------
    str
        The README's first paragraph after its title.

    Raises
    ------
    RecordingError
        The README (and so the raw data) is missing.

    Examples
    --------
    >>> raw_notice().startswith("**These recordings are synthetic.**")
    True
    """
    readme = paths.raw_dir() / "README.md"
    if not readme.is_file():
        raise _missing(readme)
    lines = readme.read_text(encoding="utf-8").splitlines()
    paragraph = []
    for line in lines:
        if line.startswith("#") or (not line.strip() and not paragraph):
            continue
        if not line.strip():
            break
        paragraph.append(line.strip())
    return " ".join(paragraph)
