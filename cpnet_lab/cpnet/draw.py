"""Presentation of a CP-net: Table 2 layout (:func:`cpt_table`) and Fig. 6 drawing (:func:`draw`).

Use through :meth:`cpnet_lab.cpnet.network.CPNet.cpt_table` and :meth:`cpnet_lab.cpnet.network.CPNet.draw`.
"""

from __future__ import annotations

from cpnet_lab.errors import CPNetError

__all__ = ["cpt_table", "draw", "condition_text", "preference_text", "optimal_sweep"]


def condition_text(condition) -> str:
    """``{"P7": 1, "P8": 1}`` -> ``"P7 = 1 ∧ P8 = 1"``; ``{}`` -> ``"/"`` (Table 2 style).

    Parameters
    ----------
    condition : mapping
        ``{parent: value}`` of one CPT row; empty for a root.

    Returns
    -------
    str
    """
    if not condition:
        return "/"
    return " ∧ ".join(f"{p} = {v}" for p, v in condition.items())


def preference_text(var, order) -> str:
    """``("P7", (1, 0))`` -> ``"P7 = 1 ≻ P7 = 0"`` (Table 2 style).

    Parameters
    ----------
    var : str
        Variable name.
    order : sequence
        Its values, best first.

    Returns
    -------
    str
    """
    return " ≻ ".join(f"{var} = {v}" for v in order)


def _ordered_variables(net, order):
    if order == "topological":
        return net.topological_order() if net.is_acyclic() else net.variables
    if order == "variables":
        return net.variables
    raise CPNetError(f"order must be 'topological' or 'variables', got {order!r}")


def optimal_sweep(net):
    """The outcome of the forward sweep, or None for a cyclic net.

    Parameters
    ----------
    net : CPNet

    Returns
    -------
    dict or None
        ``{var: value}`` of :meth:`CPNet.optimal_outcome` (a missing CPT row
        takes the first domain value); None when the net is cyclic.
    """
    if not net.is_acyclic():
        return None
    return net.optimal_outcome(missing="first")


def _is_printed(row, optimum):
    return optimum is not None and all(optimum[p] == v for p, v in row["if"].items())


def cpt_table(net, order="topological"):
    """The CPTs of ``net`` in Table 2's layout, marking the rows Table 2 prints.

    Parameters
    ----------
    net : CPNet
    order : {"topological", "variables"}
        Row order (a cyclic net always uses variable order).

    Returns
    -------
    pandas.DataFrame
        Columns Variable, Condition, Preference and ``printed``: True for the
        row on the forward sweep to the optimum (the row whose condition the
        optimum satisfies, one per variable; all False for a cyclic net).
        One line per CPT row present, rows of a variable in mixed-radix order
        of its parents' values.
    """
    import pandas as pd

    d = net.to_dict()
    optimum = optimal_sweep(net)
    lines = []
    for var in _ordered_variables(net, order):
        for row in d["cpt"][var]:
            lines.append({"Variable": var, "Condition": condition_text(row["if"]),
                          "Preference": preference_text(var, row["prefer"]),
                          "printed": _is_printed(row, optimum)})
    return pd.DataFrame(lines, columns=["Variable", "Condition", "Preference", "printed"])


def _layout(net):
    """Node positions: one row per generation (longest path from a root), roots on top."""
    g = net.graph
    if net.is_acyclic():
        level = {}
        for v in net.topological_order():
            level[v] = 1 + max((level[p] for p in net.parents[v]), default=-1)
    else:
        level = {v: 0 for v in net.variables}
    rows = {}
    for v in net.variables:
        rows.setdefault(level[v], []).append(v)
    pos = {}
    width = max(len(r) for r in rows.values())
    for lev, members in rows.items():
        offset = (width - len(members)) / 2.0
        for k, v in enumerate(members):
            pos[v] = (offset + k + 0.5, -1.6 * lev)
    return g, pos


def draw(net, ax=None, show_cpt=True, max_rows=4):
    """Draw ``net``'s dependency graph, CPTs as small tables beside the nodes (Fig. 6 style).

    Parameters
    ----------
    net : CPNet
    ax : matplotlib.axes.Axes, optional
        Target axes; a new figure sized to the net is made when None.
    show_cpt : bool
        Print each CPT (condition: order) under its node.
    max_rows : int
        At most this many CPT rows per node, then a line "… (k more)".  The
        row on the forward sweep to the optimum (the one Table 2 prints) comes
        first, so it is never the one cut.

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    if int(max_rows) < 1:
        raise CPNetError(f"max_rows must be at least 1, got {max_rows}")
    g, pos = _layout(net)
    if ax is None:
        width = max(x for x, _ in pos.values()) + 0.5
        depth = -min(y for _, y in pos.values()) + 1.6
        _, ax = plt.subplots(figsize=(max(4.0, 1.9 * width), max(3.0, 1.3 * depth)))
    radius = 0.22
    d = net.to_dict()
    optimum = optimal_sweep(net) if show_cpt else None
    for u, v in g.edges:
        (x0, y0), (x1, y1) = pos[u], pos[v]
        ax.annotate("", xy=(x1, y1), xytext=(x0, y0),
                    arrowprops=dict(arrowstyle="-|>", color="0.25", lw=1.0,
                                    shrinkA=radius * 72, shrinkB=radius * 72,
                                    connectionstyle="arc3,rad=0.08"))
    for var, (x, y) in pos.items():
        ax.add_patch(Circle((x, y), radius, facecolor="#dbe9f6", edgecolor="#1f4e79", lw=1.2, zorder=3))
        ax.text(x, y, var, ha="center", va="center", fontsize=9, zorder=4)
        if show_cpt:
            rows = d["cpt"][var]
            rows = ([r for r in rows if _is_printed(r, optimum)]
                    + [r for r in rows if not _is_printed(r, optimum)])
            lines = [(condition_text(r["if"]).replace(" ∧ ", ",").replace(" = ", "=") + ": "
                      if r["if"] else "") + " ≻ ".join(str(v) for v in r["prefer"])
                     for r in rows[:max_rows]]
            if len(rows) > max_rows:
                lines.append(f"… ({len(rows) - max_rows} more)")
            if not rows:
                lines = ["(no rows)"]
            # A node with parents above and children below has arrows leaving on
            # both sides: its box goes half a column to the right, level with the
            # node, where those arrows have already bent away.  Roots and leaves
            # keep the box below-right.
            inner = g.out_degree(var) > 0 and g.in_degree(var) > 0
            anchor = ((x + 0.6 + radius, y, "center") if inner
                      else (x + radius * 1.2, y - radius * 1.1, "top"))
            ax.text(anchor[0], anchor[1], "\n".join(lines), ha="left", va=anchor[2],
                    fontsize=6.5, family="DejaVu Sans", zorder=4,
                    bbox=dict(boxstyle="square,pad=0.25", facecolor="white", edgecolor="0.6", lw=0.6))
    xs = [x for x, _ in pos.values()]
    ys = [y for _, y in pos.values()]
    ax.set_xlim(min(xs) - 0.6, max(xs) + 1.4)
    ax.set_ylim(min(ys) - 1.2, max(ys) + 0.5)
    ax.set_aspect("equal")
    ax.axis("off")
    if net.name:
        ax.set_title(net.name)
    return ax
