"""Bounded text and HTML summaries of a CP-net (``repr``, IPython pretty printing, notebook display).

Each summary lists at most :data:`SHOWN_VARIABLES` variables and counts the
rest, and counts missing CPT rows without listing them, so displaying a net of
20,000 variables or one with a 40-parent incomplete table costs time linear in
the net and prints a few lines.
"""

from __future__ import annotations

from html import escape

__all__ = ["SHOWN_VARIABLES", "summary_line", "summary_text", "summary_html"]

#: Variables listed by :func:`summary_text` and :func:`summary_html`.
SHOWN_VARIABLES = 12


def _plural(n, word):
    return f"{n} {word}{'' if n == 1 else 's'}"


def summary_line(net):
    """One line: name, variable and edge counts, acyclicity, missing rows.

    Examples
    --------
    >>> from cpnet_lab.cpnet import random_cpnet
    >>> repr(random_cpnet(2000, max_parents=1, seed=0))
    '<CPNet: 2000 variables, 1019 edges, acyclic>'
    """
    edges = sum(len(p) for p in net._par)
    label = f" {net.name!r}" if net.name else ""
    extra = f", {_plural(net.n_missing_rows(), 'missing row')}" if net.incomplete else ""
    return (f"<CPNet{label}: {_plural(len(net.variables), 'variable')}, {_plural(edges, 'edge')}, "
            f"{'acyclic' if net.is_acyclic() else 'cyclic'}{extra}>")


def _rows(net):
    """(variable, domain text, parents text, rows text) of the first SHOWN_VARIABLES variables."""
    out = []
    for i, var in enumerate(net.variables[:SHOWN_VARIABLES]):
        dom = net._dom[i]
        dom_text = ", ".join(map(str, dom[:4])) + (f", … ({len(dom)} values)" if len(dom) > 4 else "")
        ps = [net.variables[j] for j in net._par[i]]
        par_text = ", ".join(ps[:6]) + (f", … ({len(ps)} parents)" if len(ps) > 6 else "")
        rows_text = f"{len(net._rows[i])}/{net._nrows[i]}"
        out.append((var, dom_text, par_text or "—", rows_text))
    return out


def summary_text(net):
    """A few lines: :func:`summary_line`, then one line per listed variable.

    Examples
    --------
    >>> from cpnet_lab.cpnet import random_cpnet
    >>> print(summary_text(random_cpnet(3, seed=1)))  # doctest: +NORMALIZE_WHITESPACE
    <CPNet: 3 variables, 1 edge, acyclic>
      X1 ∈ {0, 1}  parents: —  rows 1/1
      X2 ∈ {0, 1}  parents: X1  rows 2/2
      X3 ∈ {0, 1}  parents: —  rows 1/1
    """
    lines = [summary_line(net)]
    lines += [f"  {var} ∈ {{{dom}}}  parents: {par}  rows {rows}" for var, dom, par, rows in _rows(net)]
    hidden = len(net.variables) - SHOWN_VARIABLES
    if hidden > 0:
        lines.append(f"  … {_plural(hidden, 'more variable')}")
    return "\n".join(lines)


def summary_html(net):
    """An HTML table of the listed variables under :func:`summary_line` (escaped)."""
    head = "<tr><th>variable</th><th>domain</th><th>parents</th><th>CPT rows</th></tr>"
    body = "".join("<tr>" + "".join(f"<td>{escape(str(c))}</td>" for c in row) + "</tr>"
                   for row in _rows(net))
    hidden = len(net.variables) - SHOWN_VARIABLES
    more = f"<p>… {escape(_plural(hidden, 'more variable'))}</p>" if hidden > 0 else ""
    return (f"<div><p><code>{escape(summary_line(net))}</code></p>"
            f"<table>{head}{body}</table>{more}</div>")
