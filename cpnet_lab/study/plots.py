"""The study's figures, drawn by the series' own figure functions, and written reproducibly.

* :func:`figure_set` — every figure of a :class:`~cpnet_lab.study.run.StudyResult`: Fig. 4 (the
  reaches in 3-D, :func:`cpnet_lab.recordings.preprocessing.plot_trajectories`), Fig. 5 (their
  profiles and codes, :func:`cpnet_lab.recordings.encoding.plot_point_profile`), the network
  (:func:`cpnet_lab.learning.plots.plot_cpnet`), Fig. 7 (:func:`cpnet_lab.planning.plots.plot_fig7`),
  the joint trajectories of the replays (:func:`cpnet_lab.planning.plots.plot_joint_trajectories`)
  and the α phase map (:func:`plot_study_phase_map`);
* :func:`write_png` — a PNG without date or version metadata (byte-identical reruns).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["FIGURES", "plot_study_phase_map", "figure_set", "write_png"]

#: File stem → what the figure shows (the order of the report).
FIGURES = {
    "fig4_reaches": "Fig. 4: the study's reaches from the start D0 to the target (11 points each)",
    "fig5_profiles": "Fig. 5: distance from D0 of each point against the reference line; the code of each reach",
    "cpnet": "The learned CP-net with its CPT rows (Fig. 6 style)",
    "fig7_optimum": "Fig. 7: the decoded optimum (minimum jerk) among the recorded reaches",
    "joint_trajectories": "The decoded optimum replayed on the KR210 (closed-form IK) and on the human arm",
    "alpha_phase_map": "Which structure Alg. 2 learns over (α1, α2); the study's thresholds starred",
}


def plot_study_phase_map(phase: dict, alpha1: float, alpha2: float):
    """Two panels over the (α1, α2) grid: where the study's structure is learned, and how many
    distinct structures there are.

    Parameters
    ----------
    phase : dict
        ``alpha1``, ``alpha2`` (grids), ``codes`` (shape (len(alpha1), len(alpha2))), ``labels``
        and ``label`` (the study's structure), as :attr:`StudyResult.phase`.
    alpha1, alpha2 : float
        The study's thresholds, starred.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> grid = np.linspace(0, 1, 3)
    >>> fig = plot_study_phase_map({"alpha1": grid, "alpha2": grid, "codes": np.eye(3, dtype=int),
    ...                             "labels": ["a", "b"], "label": "b"}, 0.5, 0.5)
    >>> len(fig.axes)
    3
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    a1, a2, codes = np.asarray(phase["alpha1"]), np.asarray(phase["alpha2"]), np.asarray(phase["codes"])
    labels, label = list(phase["labels"]), phase["label"]
    own = labels.index(label) if label in labels else -1
    extent = (a2[0], a2[-1], a1[0], a1[-1])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    axes[0].imshow((codes == own).astype(int), origin="lower", extent=extent, aspect="auto",
                   cmap=ListedColormap(["0.85", "tab:orange"]), vmin=0, vmax=1, interpolation="nearest")
    axes[0].legend(handles=[Patch(color="tab:orange", label="the study's structure"),
                            Patch(color="0.85", label="another structure")], loc="upper left", fontsize=7)
    axes[0].set_title(f"where {label} is learned", fontsize=9)
    image = axes[1].imshow(codes, origin="lower", extent=extent, aspect="auto", cmap="tab20",
                           vmin=-0.5, vmax=19.5, interpolation="nearest")
    fig.colorbar(image, ax=axes[1], label="structure (index of first appearance)")
    axes[1].set_title(f"{len(labels)} distinct structures on the grid", fontsize=9)
    for ax in axes:
        ax.set_xlabel("α2 (factor and edge threshold)")
        ax.set_ylabel("α1 (comparability threshold)")
        ax.plot(alpha2, alpha1, marker="*", color="red", ms=12, mec="black")
    fig.tight_layout()
    return fig


def figure_set(result) -> dict:
    """Every figure of a study, ``{stem: Figure}`` in the order of :data:`FIGURES`.

    Fig. 7 and the joint trajectories are left out when the optimum has undetermined bits
    (nothing was decoded).

    Parameters
    ----------
    result : cpnet_lab.study.run.StudyResult

    Returns
    -------
    dict of str to matplotlib.figure.Figure
    """
    from cpnet_lab.learning.plots import plot_cpnet
    from cpnet_lab.planning.plots import plot_fig7, plot_joint_trajectories
    from cpnet_lab.recordings.plots import plot_point_profile, plot_trajectories

    trajectories = result.trajectories
    figures = {"fig4_reaches": plot_trajectories(trajectories),
               "fig5_profiles": plot_point_profile(trajectories),
               "cpnet": plot_cpnet(result.learned)}
    if result.decoding is not None:
        figures["fig7_optimum"] = plot_fig7(result.decoding, np.array(list(trajectories.values())),
                                            list(trajectories))
        figures["joint_trajectories"] = plot_joint_trajectories([result.kr210, result.human_arm])
    figures["alpha_phase_map"] = plot_study_phase_map(result.phase, result.alpha1, result.alpha2)
    return figures


def write_png(fig, path: Path) -> Path:
    """Write ``fig`` as a PNG at :data:`cpnet_lab.figures.DPI` without date or software metadata, and
    close it.

    Returns
    -------
    pathlib.Path
    """
    import matplotlib
    import matplotlib.pyplot as plt

    from cpnet_lab import figures

    with matplotlib.rc_context(figures.style()):
        fig.savefig(path, format="png", metadata={"Software": None}, dpi=figures.DPI)
    plt.close(fig)
    return Path(path)
