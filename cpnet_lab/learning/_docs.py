"""Parameter entries shared by the docstrings of the learning stage, written once.

A docstring names an entry as ``%(db)s`` on a line of its own, indented like
the other parameters; :func:`fill_doc` replaces it with the entry below, so
``help()`` and the rendered docs show full numpy-style parameter blocks.
"""

from __future__ import annotations

import re

PARAMETERS = {
    "db": """db : PreferenceDatabase
    The comparisons ``(better, worse)``; learning needs at least two.""",
    "source": """source : EvidenceCounts or PreferenceDatabase
    Counts are computed from a database; pass :class:`EvidenceCounts` to
    reuse them across many (alpha1, alpha2).""",
    "attribute": """attribute : str
    ``Pm``, the attribute whose preference varies, e.g. ``"P6"``.""",
    "pair": """pair : (int, int)
    The two values ``(Pm, P'm)`` of Definition 1, default ``(0, 1)``.""",
    "condition": """condition : str
    ``Pn``, the context attribute.""",
    "value": """value : int
    ``b``, the value of ``Pn`` (0 or 1).""",
    "reading": """reading : {"unordered", "ordered"}
    Definition 1 reading (``LearningOptions.pair_reading``).""",
    "strict": """strict : bool
    ``>`` (True, the paper) or ``>=`` in the threshold tests.""",
    "alphas": """alpha1, alpha2 : int, float, fractions.Fraction or decimal.Decimal
    Thresholds in [0, 1] of Definitions 2 and 5 and Alg. 2, compared
    exactly with the ratios of counts: a float means the decimal it prints
    as (``0.7`` is 7/10, see :func:`cpnet_lab.learning.exact.exact_threshold`);
    pass ``Fraction(2, 3)`` for a value with no finite decimal.""",
    "grids": """alpha1_grid, alpha2_grid : sequence of threshold values
    Values in [0, 1], each read as ``alpha1``/``alpha2`` are.""",
    "options": """options : LearningOptions, optional
    The readings of the text that it leaves open; default the paper's.
**overrides
    Fields of :class:`LearningOptions` that replace those of ``options``,
    e.g. ``cpt_rule="pairwise_vote"``.""",
    "subset": """%(db)s
%(attribute)s
%(pair)s
%(condition)s
%(value)s
%(reading)s""",
    "pair_args": """%(db)s
%(attribute)s
%(pair)s
%(reading)s""",
    "learn_db": """%(db)s
%(alphas)s
%(options)s""",
    "learn_source": """%(source)s
%(alphas)s
%(options)s""",
    "grid_args": """%(source)s
%(grids)s
%(options)s""",
    "learned": """learned : Learned
    The result of :func:`cpnet_lab.learning.learn`.""",
}

_MARK = re.compile(r"^(?P<indent>[ ]*)%\((?P<name>\w+)\)s[ ]*$", re.MULTILINE)


def fill_doc(obj):
    """Replace the ``%(name)s`` lines of ``obj.__doc__`` by :data:`PARAMETERS` entries.

    Parameters
    ----------
    obj : function or class

    Returns
    -------
    obj, with its docstring filled.

    Raises
    ------
    KeyError
        A placeholder with no entry (a programming error, found at import).
    """
    def entry(match):
        indent = match.group("indent")
        text = PARAMETERS[match.group("name")]
        return "\n".join(indent + line if line else line for line in text.splitlines())

    if obj.__doc__:
        doc = obj.__doc__
        while _MARK.search(doc):             # entries may name other entries
            doc = _MARK.sub(entry, doc)
        obj.__doc__ = doc
    return obj
