"""The readings of §3 that the text leaves open, declared once.

Each field of :class:`LearningOptions` carries, in its dataclass metadata, the
values it allows, the alternatives the explanation tables try, the erratum
that records the reading and a one-line description.  The class docstring,
the validation, :data:`OPTION_CHOICES` and :func:`options_frame` are all
derived from that declaration.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

import numpy as np

from cpnet_lab.errors import LearningError
from cpnet_lab.learning.exact import exact_threshold

__all__ = ["LearningOptions", "OPTION_CHOICES", "resolve_options", "options_frame", "value_pairs"]

#: The Definition 1 readings of a value pair (``LearningOptions.pair_reading``).
_READINGS = ("unordered", "ordered")


def _option(default, allowed, erratum: str, doc: str, shown=None):
    """A field with its declaration: ``allowed`` None means "a threshold in [0, 1] or None"."""
    return field(default=default, metadata={
        "allowed": allowed, "erratum": erratum, "doc": doc,
        "shown": tuple(allowed) if shown is None else tuple(shown)})


@dataclass(frozen=True)
class LearningOptions:
    direction: str = _option(
        "condition_is_parent", ("condition_is_parent", "varying_is_parent"),
        "learning-alg2-edge-direction",
        "Which attribute of ``g3(Pm, Pn)`` becomes the parent: ``Pn``, the condition "
        "(default), or ``Pm``.")
    strict: bool = _option(
        True, (True, False), "learning-alg2-strict",
        "``>`` (default) or ``>=`` in the alpha1, factor and edge tests.")
    edge_threshold: float | None = _option(
        None, None, "learning-alg2-alpha2-double-role",
        "Threshold of ``g3`` for drawing an edge, read exactly like alpha2; None (default) "
        "means alpha2.", shown=(None, 0.6, 0.8))
    pair_reading: str = _option(
        "unordered", ("unordered", "ordered"), "learning-def1-unordered-pair",
        "Definition 1: either side may win (default) or only comparisons won by the first "
        "value.")
    tie_break: str = _option(
        "attribute_order", ("attribute_order", "reverse_attribute_order"), "learning-alg2-ties",
        "Processing order of equal ``g3`` values: by (child, parent) in attribute order "
        "(default) or reversed.")
    cycles: str = _option(
        "drop_lowest", ("drop_lowest", "error"), "learning-alg2-cycles",
        "Remove the lowest-``g3`` edge of a cycle (default) or raise.")
    cpt_rule: str = _option(
        "literal", ("literal", "pairwise_vote"), "learning-alg3-sums",
        "Alg. 3's Sums as printed (default) or the ceteris-paribus pairwise vote.")
    cpt_condition: str = _option(
        "own", ("own", "both"), "learning-alg3-parent-condition",
        "How the literal rule restricts to a parent assignment: each counted outcome's own "
        "parents (default) or both outcomes'.")

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            allowed = f.metadata["allowed"]
            if allowed is None:
                if value is not None:
                    exact_threshold(f.name, value)
            elif isinstance(allowed[0], bool):
                if not isinstance(value, (bool, np.bool_)):
                    raise LearningError(f"option {f.name} must be True or False, got {value!r}")
                object.__setattr__(self, f.name, bool(value))
            elif not isinstance(value, str) or value not in allowed:
                raise LearningError(f"option {f.name}={value!r} is not one of {allowed}")

    @property
    def edge_threshold_exact(self):
        """``edge_threshold`` as a :class:`fractions.Fraction`, or None."""
        if self.edge_threshold is None:
            return None
        return exact_threshold("edge_threshold", self.edge_threshold)


def _class_doc() -> str:
    lines = ["The readings of §3 that the text leaves open (defaults: the paper's).", "",
             "Every field is declared with its allowed values and its erratum key",
             "(``dataclasses.fields(LearningOptions)[i].metadata``).", "",
             "Attributes", "----------"]
    for f in fields(LearningOptions):
        allowed = f.metadata["allowed"]
        kind = ("{" + ", ".join(repr(a) for a in allowed) + "}" if allowed is not None
                else "threshold in [0, 1] or None")
        lines += [f"{f.name} : {kind}",
                  f"    {f.metadata['doc']} Erratum ``{f.metadata['erratum']}``."]
    lines += ["", "Examples", "--------",
              ">>> LearningOptions(cpt_rule='pairwise_vote').cpt_rule",
              "'pairwise_vote'",
              ">>> LearningOptions(direction='up')",
              "Traceback (most recent call last):",
              "...",
              "cpnet_lab.errors.LearningError: option direction='up' is not one of "
              "('condition_is_parent', 'varying_is_parent')"]
    return "\n".join(lines)


LearningOptions.__doc__ = _class_doc()

#: ``(option, values shown by the explanation tables, erratum key)`` per option, derived
#: from the field declarations of :class:`LearningOptions`.
OPTION_CHOICES = tuple((f.name, f.metadata["shown"], f.metadata["erratum"])
                       for f in fields(LearningOptions))


def resolve_options(options: LearningOptions | None, overrides: dict) -> LearningOptions:
    """``options`` (default :class:`LearningOptions`) with the keyword ``overrides`` applied.

    Parameters
    ----------
    options : LearningOptions or None
    overrides : dict
        Field names of :class:`LearningOptions` and their values.

    Returns
    -------
    LearningOptions

    Raises
    ------
    LearningError
        ``options`` is not a LearningOptions, an unknown field, or a bad value.

    Examples
    --------
    >>> resolve_options(None, {"strict": False}).strict
    False
    """
    base = LearningOptions() if options is None else options
    if not isinstance(base, LearningOptions):
        raise LearningError(f"options must be a LearningOptions, got {type(base).__name__}")
    known = sorted(f.name for f in fields(LearningOptions))
    unknown = sorted(set(overrides) - set(known))
    if unknown:
        raise LearningError(f"unknown learning option(s) {unknown}; choose from {known}")
    return replace(base, **overrides) if overrides else base


def options_frame():
    """The declaration of every option as a table.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``option``; columns ``default``, ``allowed``, ``shown``
        (the alternatives the explanation tables try), ``erratum`` and
        ``meaning``.

    Examples
    --------
    >>> options_frame().loc["cycles", "erratum"]
    'learning-alg2-cycles'
    """
    import pandas as pd

    rows = [{"option": f.name, "default": repr(f.default),
             "allowed": ("threshold in [0, 1] or None" if f.metadata["allowed"] is None
                         else ", ".join(map(repr, f.metadata["allowed"]))),
             "shown": ", ".join(map(repr, f.metadata["shown"])),
             "erratum": f.metadata["erratum"], "meaning": f.metadata["doc"]}
            for f in fields(LearningOptions)]
    return pd.DataFrame(rows).set_index("option")


def value_pairs(reading: str = "unordered") -> list[tuple[int, int]]:
    """The value pairs ``(Pm, P'm)`` of a binary attribute under a Definition 1 reading.

    Parameters
    ----------
    reading : {"unordered", "ordered"}
        ``"unordered"``: one pair, either side may win; ``"ordered"``: both orders.

    Returns
    -------
    list of (int, int)

    Examples
    --------
    >>> value_pairs(), value_pairs("ordered")
    ([(0, 1)], [(0, 1), (1, 0)])
    """
    if reading not in _READINGS:
        raise LearningError(f"pair_reading={reading!r} is not one of {_READINGS}")
    return [(0, 1)] if reading == "unordered" else [(0, 1), (1, 0)]
