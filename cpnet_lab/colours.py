"""Colours of the figures: one distinct colour per reach, however many reaches a study has.

No matplotlib at import (computing stages may import this); the colour
helpers of matplotlib are loaded on first call.

Examples
--------
>>> from cpnet_lab.colours import reach_palette
>>> reach_palette(3)
['#1f77b4', '#ff7f0e', '#2ca02c']
"""

from __future__ import annotations

from cpnet_lab.errors import InputError

__all__ = ["reach_palette"]


def _free_hue(u: float, kept: list, width: float = 0.05) -> float:
    """The point a fraction ``u`` of the way round the colour wheel without the arcs ``kept ± width``."""
    blocked, last = [], None
    for h in kept:                                     # merged arcs, each [start, end) from start, turns
        if last is not None and h - width <= last[1]:
            last[1] = h + width
        else:
            last = [h - width, h + width]
            blocked.append(last)
    if not blocked:
        return u
    start = blocked[0][1]                              # walk the free arcs from the end of the first blocked one
    arcs, position = [], start
    for a, b in blocked[1:] + [[blocked[0][0] + 1.0, blocked[0][1] + 1.0]]:
        if a > position:                               # an arc swallowed by a neighbour across 0 is empty
            arcs.append((position, a))
        position = max(position, b)
    total = sum(b - a for a, b in arcs)
    left = u * total
    for a, b in arcs:
        if left < b - a:
            return (a + left) % 1.0
        left -= b - a
    return arcs[-1][1] % 1.0


def reach_palette(n: int, avoid=()) -> list:
    """``n`` distinct colours, one per reach.

    Matplotlib's ten-colour cycle up to ten reaches (when nothing is avoided);
    beyond that ``n`` hues evenly spaced round the colour wheel, taken in
    strides so that reaches next to each other in a legend get far-apart hues,
    at three lightnesses in turn.  No two reaches share a colour (the
    ten-colour cycle gives the 11th reach the 1st one's blue).

    Parameters
    ----------
    n : int
        Number of reaches, >= 0.
    avoid : sequence of colours, optional
        Colours kept for something else (the optimum's orange): hues within
        0.05 of a turn of theirs are left out of the wheel, which is then used
        for any ``n``.

    Returns
    -------
    list of str
        Hex colours ``#rrggbb``.

    Examples
    --------
    >>> reach_palette(2)
    ['#1f77b4', '#ff7f0e']
    >>> len(set(reach_palette(11))), len(set(reach_palette(200)))
    (11, 200)
    >>> import colorsys
    >>> from matplotlib.colors import to_rgb
    >>> hues = [colorsys.rgb_to_hls(*to_rgb(c))[0] for c in reach_palette(40, avoid=["tab:orange"])]
    >>> min(abs(h - colorsys.rgb_to_hls(*to_rgb("tab:orange"))[0]) for h in hues) > 0.049   # 0.05, to 8-bit rounding
    True
    """
    import colorsys
    import math

    from matplotlib.colors import to_hex, to_rgb

    from cpnet_lab._checks import as_count

    n = as_count(n, "n (number of reaches)")
    try:
        kept = sorted(colorsys.rgb_to_hls(*to_rgb(colour))[0] for colour in avoid)
    except (TypeError, ValueError) as exc:
        raise InputError(f"reach_palette: avoid must be a sequence of matplotlib colours, got {avoid!r}") from exc
    if n <= 10 and not kept:
        import matplotlib.pyplot as plt

        return [to_hex(plt.cm.tab10(k)) for k in range(n)]
    step = next((s for s in range(max(2, round(0.382 * n)), n) if math.gcd(s, n) == 1), 1)
    hues = [_free_hue(k * step % n / n, kept) for k in range(n)]
    return [to_hex(colorsys.hls_to_rgb(hue, (0.36, 0.52, 0.44)[k % 3], 0.8)) for k, hue in enumerate(hues)]
