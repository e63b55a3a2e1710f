"""Drawing the arm models: Fig. 1 (stick arm with joint axes) and Fig. 2 (D–H frames).

Pure matplotlib on 3-D axes; every function takes an ``ax`` (a
``projection="3d"`` Axes) and returns it, so notebooks compose figures and
export them with :func:`cpnet_lab.figures.save`.
"""

from __future__ import annotations

import numpy as np

from cpnet_lab._checks import as_float_array
from cpnet_lab.errors import InputError
from cpnet_lab.arm.dh import DHTable, forward_kinematics

__all__ = ["new_3d_axes", "draw_arm", "draw_dh_frames", "draw_workspace", "set_equal_aspect"]

_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
#: zorder of labels: above the depth-sorted markers and lines of a 3-D Axes.
_LABEL_ZORDER = 1000


def _screen_basis(ax):
    """Unit vectors (right, up) of the screen plane of a 3-D Axes' current view, shape (2, 3)."""
    elev, azim = np.radians(ax.elev), np.radians(ax.azim)
    right = np.array([-np.sin(azim), np.cos(azim), 0.0])
    up = np.array([-np.sin(elev) * np.cos(azim), -np.sin(elev) * np.sin(azim), np.cos(elev)])
    return np.stack([right, up])


def _pick_spot(candidates, obstacles, placed, basis, clearance=None):
    """A label position among ``candidates`` (3-D, in preference order).

    The first candidate whose on-screen distance to every obstacle and every
    label already placed is at least ``clearance`` (m); otherwise (or with
    ``clearance=None``) the candidate with the largest such distance.
    """
    blockers = np.vstack([obstacles] + placed) if placed else obstacles
    flat_blockers = blockers @ basis.T
    scores = np.array([np.min(np.linalg.norm(flat_blockers - c @ basis.T, axis=1)) for c in candidates])
    if clearance is not None and np.any(scores >= clearance):
        return candidates[int(np.flatnonzero(scores >= clearance)[0])]
    return candidates[int(np.argmax(scores))]


def _polyline_samples(points, per_segment: int = 8) -> np.ndarray:
    """Points along a polyline (shape (N, 3)), ``per_segment`` per segment, ends included."""
    t = np.linspace(0.0, 1.0, per_segment + 1)[:, None]
    parts = [a + t * (b - a) for a, b in zip(points[:-1], points[1:])]
    return np.vstack(parts) if parts else np.asarray(points, dtype=float)


def _coincident_groups(origins, tolerance: float) -> list:
    """Indices of origins grouped by position (within ``tolerance`` m), in first-seen order."""
    groups = []
    for i, origin in enumerate(origins):
        for group in groups:
            if np.linalg.norm(origins[group[0]] - origin) <= tolerance:
                group.append(i)
                break
        else:
            groups.append([i])
    return groups


def new_3d_axes(fig, position=111, elev: float = 18.0, azim: float = -60.0):
    """Add a 3-D Axes to ``fig`` with a fixed view and metre labels.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Figure that receives the Axes.
    position : int or tuple, optional
        Subplot position as accepted by ``fig.add_subplot`` (e.g. ``121``).
    elev, azim : float, optional
        Elevation and azimuth of the view, degrees.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        The new Axes, axes labelled ``x (m)``, ``y (m)``, ``z (m)``.
    """
    ax = fig.add_subplot(position, projection="3d")
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    return ax


def set_equal_aspect(ax, points) -> None:
    """Make the 3-D axes cubic around ``points``, with a 10 % margin.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        Axes whose limits and box aspect are set.
    points : array_like, shape (N, 3) or (..., 3)
        Points that must be visible, m.

    Returns
    -------
    None

    Raises
    ------
    InputError
        If ``points`` is not numeric, empty, not made of 3-vectors or not finite.
    """
    points = as_float_array(points, "points")
    if points.size == 0 or points.shape[-1] != 3 or not np.all(np.isfinite(points)):
        raise InputError(f"points must be a non-empty finite array of shape (N, 3), got shape {points.shape}")
    points = points.reshape(-1, 3)
    centre = (points.max(axis=0) + points.min(axis=0)) / 2
    half = max(np.ptp(points, axis=0).max() / 2, 1e-3) * 1.1
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def draw_arm(ax, dh_table: DHTable, q, axis_length: float | None = None, colour: str = "0.25",
             label: str | None = None, show_axes: bool = True, base=None):
    """Draw the chain as a stick figure with each joint's rotation axis (Fig. 1 style).

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        Target axes.
    dh_table : DHTable
        The chain.
    q : array_like, shape (nq,)
        Joint angles, rad.
    axis_length : float, optional
        Length of the drawn joint axes, m; default 15 % of the chain's reach.
    colour : str, optional
        Colour of the links.
    label : str, optional
        Legend label of the links.
    show_axes : bool, optional
        Draw joint axes as short cylinder-like segments, labelled q1..qn.
        Each label goes beyond one end of its axis, the end (and, when both
        collide, a longer offset) farthest on screen from the links, the
        joint markers and the labels already placed.
    base : array_like, shape (4, 4), optional
        Placement of the chain's base in the plot frame (default identity).

    Returns
    -------
    Axes3D
    """
    q = as_float_array(q, "draw_arm: joint angles q (one configuration)", shape=(None,))
    base = np.eye(4) if base is None else as_float_array(base, "base", shape=(4, 4))
    fk = forward_kinematics(dh_table, q)
    frames = base @ fk.joint_frames
    points = (base[:3, :3] @ fk.joint_positions.T).T + base[:3, 3]
    reach = max(np.linalg.norm(np.diff(points, axis=0), axis=1).sum(), 1e-3)
    axis_length = 0.15 * reach if axis_length is None else axis_length
    ax.plot(points[:, 0], points[:, 1], points[:, 2], "-", color=colour, lw=3, label=label,
            solid_capstyle="round")
    ax.scatter(points[1:-1, 0], points[1:-1, 1], points[1:-1, 2], color=colour, s=18, depthshade=False)
    ax.scatter(*points[-1], color="tab:orange", s=40, marker="o", depthshade=False)
    ax.scatter(*points[0], color="k", s=40, marker="s", depthshade=False)
    if show_axes:
        basis = _screen_basis(ax)
        obstacles = _polyline_samples(points)
        placed = []
        for i, frame in enumerate(frames):
            origin, z = frame[:3, 3], frame[:3, 2]
            start, end = origin - 0.5 * axis_length * z, origin + 0.5 * axis_length * z
            ax.plot(*np.stack([start, end]).T, color="tab:blue", lw=1.5)
            candidates = np.array([origin + sign * scale * axis_length * z
                                   for scale in (0.75, 1.1, 1.5) for sign in (1.0, -1.0)])
            spot = _pick_spot(candidates, obstacles, placed, basis, clearance=0.45 * axis_length)
            placed.append(spot[None, :])
            ax.text(*spot, dh_table.joints[i].name, color="tab:blue", fontsize=8, ha="center", va="center",
                    zorder=_LABEL_ZORDER)
    return ax


def draw_dh_frames(ax, dh_table: DHTable, q, length: float | None = None, base=None, labels: bool = True,
                   axis_legend: bool = True):
    """Draw every D–H frame (x red, y green, z blue) of the chain at ``q`` (Fig. 2 style).

    Parameters
    ----------
    ax : Axes3D
        Target axes.
    dh_table : DHTable
        The chain.
    q : array_like, shape (nq,)
        Joint angles, rad.
    length : float, optional
        Arrow length, m; default 10 % of the chain's reach.
    base : array_like, shape (4, 4), optional
        Placement of the chain's base in the plot frame.
    labels : bool, optional
        Annotate frames {0}..{n} and the end effector.  Frames sharing an
        origin get one label (e.g. ``{4}{5}{6} wrist``), placed beside the
        origin on the side farthest on screen from the chain and the other
        labels.
    axis_legend : bool, optional
        Add a legend saying x = red, y = green, z = blue.

    Returns
    -------
    Axes3D
    """
    q = as_float_array(q, "draw_dh_frames: joint angles q (one configuration)", shape=(None,))
    base = np.eye(4) if base is None else as_float_array(base, "base", shape=(4, 4))
    fk = forward_kinematics(dh_table, q)
    frames = [base] + list(base @ fk.joint_frames) + [base @ fk.end_effector]
    names = ["{0}"] + [f"{{{i + 1}}}" for i in range(dh_table.nq)] + [dh_table.end_effector]
    origins = np.array([f[:3, 3] for f in frames])
    reach = max(np.linalg.norm(np.diff(origins, axis=0), axis=1).sum(), 1e-3)
    length = 0.1 * reach if length is None else length
    ax.plot(origins[:, 0], origins[:, 1], origins[:, 2], ":", color="0.5", lw=1)
    for frame in frames:
        for k, colour in enumerate(_AXIS_COLOURS):
            ax.quiver(*frame[:3, 3], *(frame[:3, k] * length), color=colour, lw=1.2, arrow_length_ratio=0.2)
    if labels:
        basis = _screen_basis(ax)
        obstacles = _polyline_samples(origins)
        placed = []
        directions = [np.cos(a) * basis[0] + np.sin(a) * basis[1] for a in np.radians(np.arange(0, 360, 45))]
        for group in _coincident_groups(origins, 1e-6 * reach):
            frame_names = [names[i] for i in group if names[i].startswith("{")]
            others = [names[i] for i in group if not names[i].startswith("{")]
            text = "".join(frame_names) + (" " if frame_names and others else "") + " ".join(others)
            origin = origins[group[0]]
            candidates = np.array([origin + 1.6 * length * d for d in directions])
            spot = _pick_spot(candidates, obstacles, placed, basis)
            placed.append(spot[None, :])
            ax.text(*spot, text, fontsize=7, ha="center", va="center", zorder=_LABEL_ZORDER,
                    bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none", "alpha": 0.8})
    if axis_legend:
        from matplotlib.lines import Line2D

        handles = [Line2D([], [], color=c, lw=2, label=f"{axis} axis") for c, axis in zip(_AXIS_COLOURS, "xyz")]
        ax.legend(handles=handles, loc="upper left", fontsize=7, title="frame axes", title_fontsize=7)
    return ax


def draw_workspace(ax, points, colour: str = "tab:blue", label: str | None = None, size: float = 1.0,
                   alpha: float = 0.15):
    """Scatter sampled end-effector positions as a point cloud.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        Target axes.
    points : array_like, shape (N, 3)
        Positions, m (e.g. from :func:`cpnet_lab.arm.dh.sample_workspace`).
    colour : str, optional
        Marker colour.
    label : str, optional
        Legend label.
    size : float, optional
        Marker area, points².
    alpha : float, optional
        Marker opacity in [0, 1].

    Returns
    -------
    Axes3D

    Raises
    ------
    InputError
        If ``points`` is not numeric or not of shape (N, 3).
    """
    points = as_float_array(points, "workspace points", shape=(None, 3))
    ax.scatter(points[:, 0], points[:, 1], points[:, 2], s=size, alpha=alpha, color=colour, label=label,
               depthshade=False, rasterized=True)
    return ax
