"""The errata and interpretation table of the reproduction.

The paper's recordings were never published, some definitions are ambiguous
and its tables have typos.  Each module that meets such a point declares it
next to the code, in a module-level tuple ``ERRATA`` of :class:`Erratum`; this
module gathers them in pipeline order, so a notebook can show the entries of
its own section and the overview notebook the whole table.

This module names no stage: the collector is handed the stage packages
(``stages=``), by default those of :func:`cpnet_lab.stage_packages`, the front
door that knows the stages.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass, asdict
from types import ModuleType
from typing import Sequence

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


def _stage_packages(stages: Sequence[ModuleType] | None) -> tuple[ModuleType, ...]:
    if stages is None:
        import cpnet_lab

        return cpnet_lab.stage_packages()
    stages = tuple(stages)
    bad = [s for s in stages if not isinstance(s, ModuleType) or not hasattr(s, "__path__")]
    if bad:
        raise InputError(f"stages must be packages (modules with __path__), got {bad[0]!r}")
    return stages


def _short(package: ModuleType) -> str:
    return package.__name__.split(".", 1)[-1]


def pipeline_modules(stages: Sequence[ModuleType] | None = None) -> tuple[str, ...]:
    """Every module of the given stage packages, in the order they are given.

    Parameters
    ----------
    stages : sequence of module, optional
        Stage packages in pipeline order; default
        :func:`cpnet_lab.stage_packages`.  The modules of one stage come in
        name order.

    Returns
    -------
    tuple of str
        Names relative to ``cpnet_lab`` (``"arm.dh"``).

    Examples
    --------
    >>> from cpnet_lab import errata
    >>> errata.pipeline_modules()[0].split(".")[0]
    'arm'
    """
    names = []
    for package in _stage_packages(stages):
        names.extend(f"{_short(package)}.{info.name}"
                     for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda info: info.name)
                     if not info.name.startswith("_"))
    return tuple(names)


def _collect(stages=None):
    """Yield ``(module_name, Erratum)`` for every module of the stages, checking key uniqueness."""
    seen: dict[str, str] = {}
    packages = _stage_packages(stages)
    for name in pipeline_modules(packages):
        root = packages[0].__name__.split(".")[0]
        for entry in getattr(importlib.import_module(f"{root}.{name}"), "ERRATA", ()):
            if entry.key in seen:
                raise InputError(f"erratum key {entry.key!r} declared in both {seen[entry.key]} and {name}")
            seen[entry.key] = name
            yield name, entry


def all_errata(stages: Sequence[ModuleType] | None = None) -> list[Erratum]:
    """Collect ``ERRATA`` from every module of the stages, in pipeline order.

    Parameters
    ----------
    stages : sequence of module, optional
        Default :func:`cpnet_lab.stage_packages`.

    Returns
    -------
    list of Erratum
        Every entry; keys are unique across modules.
    """
    return [entry for _, entry in _collect(stages)]


def table(where: str | None = None, stages: Sequence[ModuleType] | None = None):
    """Return the errata as a pandas DataFrame indexed by key.

    Parameters
    ----------
    where : str, optional
        Only the entries of one stage (``"learning"``) or of one module of a
        stage (``"recordings.filtering"``); every entry by default.
    stages : sequence of module, optional
        The stage packages to collect from; default :func:`cpnet_lab.stage_packages`.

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

    packages = _stage_packages(stages)
    names = tuple(_short(p) for p in packages)
    modules = pipeline_modules(packages)
    if where is not None and where not in names and where not in modules:
        raise InputError(f"unknown stage or module {where!r}; choose a stage from {names} "
                         f"or a module from {modules}")
    rows = [{"module": name, **asdict(entry)} for name, entry in _collect(packages)
            if where is None or name == where or name.startswith(f"{where}.")]
    frame = pd.DataFrame(rows, columns=["module", "key", "where", "kind", "paper", "ours", "why"])
    return frame.set_index("key")
