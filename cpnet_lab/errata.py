"""The errata and interpretation table of the reproduction.

The paper's recordings were never published, some definitions are ambiguous
and its tables have typos.  Each module that meets such a point declares it
next to the code, in a module-level tuple ``ERRATA`` of :class:`Erratum`; this
module gathers them in pipeline order, so a notebook can show the entries of
its own section and the overview notebook the whole table.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass, asdict

from cpnet_lab.errors import InputError

__all__ = ["Erratum", "all_errata", "pipeline_modules", "table"]

_KINDS = ("erratum", "interpretation", "reconstruction")


@dataclass(frozen=True)
class Erratum:
    """One point where the reproduction departs from, or reads into, the paper.

    Attributes
    ----------
    key : str
        Short unique identifier, e.g. ``"eq1-top-right"``.
    where : str
        Location in the paper: section, equation, algorithm, table or figure.
    kind : str
        ``"erratum"`` (the paper is wrong), ``"interpretation"`` (the paper is
        ambiguous and we chose a reading) or ``"reconstruction"`` (the paper
        omits it and we built it).
    paper : str
        What the paper prints or says.
    ours : str
        What cpnet_lab does.
    why : str
        The reason, with a reference where there is one.
    """

    key: str
    where: str
    kind: str
    paper: str
    ours: str
    why: str

    def __post_init__(self):
        if self.kind not in _KINDS:
            raise InputError(f"Erratum {self.key!r}: kind must be one of {_KINDS}, got {self.kind!r}")


def pipeline_modules() -> tuple[str, ...]:
    """Every module of the pipeline's stages, in the order data flow through them.

    Stages come in the order of :data:`cpnet_lab.STAGES`; the modules of one
    stage in name order.  Names are relative to ``cpnet_lab``.

    Examples
    --------
    >>> from cpnet_lab import errata
    >>> errata.pipeline_modules()[0].split(".")[0]
    'arm'
    """
    from cpnet_lab import STAGES

    names = []
    for stage in STAGES:
        package = importlib.import_module(f"cpnet_lab.{stage}")
        names.extend(f"{stage}.{info.name}" for info in sorted(pkgutil.iter_modules(package.__path__),
                                                                key=lambda info: info.name)
                     if not info.name.startswith("_"))
    return tuple(names)


def _collect():
    """Yield ``(module_name, Erratum)`` for every pipeline module, checking key uniqueness."""
    seen: dict[str, str] = {}
    for name in pipeline_modules():
        for entry in getattr(importlib.import_module(f"cpnet_lab.{name}"), "ERRATA", ()):
            if entry.key in seen:
                raise InputError(f"erratum key {entry.key!r} declared in both {seen[entry.key]} and {name}")
            seen[entry.key] = name
            yield name, entry


def all_errata() -> list[Erratum]:
    """Collect ``ERRATA`` from every pipeline module that exists, in pipeline order.

    Returns
    -------
    list of Erratum
        Every entry; keys are unique across modules.
    """
    return [entry for _, entry in _collect()]


def table(where: str | None = None):
    """Return the errata as a pandas DataFrame indexed by key.

    Parameters
    ----------
    where : str, optional
        Only the entries of one stage (``"learning"``) or of one module of a
        stage (``"recordings.filtering"``); every entry by default.

    Returns
    -------
    pandas.DataFrame
        Columns ``module, where, kind, paper, ours, why``, indexed by ``key``.

    Examples
    --------
    >>> from cpnet_lab import errata
    >>> sorted(set(errata.table("arm")["kind"])) <= ["erratum", "interpretation", "reconstruction"]
    True
    """
    import pandas as pd

    from cpnet_lab import STAGES

    modules = pipeline_modules()
    if where is not None and where not in STAGES and where not in modules:
        raise InputError(f"unknown stage or module {where!r}; choose a stage from {STAGES} "
                         f"or a module from {modules}")
    rows = [{"module": name, **asdict(entry)} for name, entry in _collect()
            if where is None or name == where or name.startswith(f"{where}.")]
    frame = pd.DataFrame(rows, columns=["module", "key", "where", "kind", "paper", "ours", "why"])
    return frame.set_index("key")
