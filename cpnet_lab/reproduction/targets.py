"""The synthetic subject's three targets on the recorded reaches (optimum wins, agreement, percentile)."""

from __future__ import annotations

from dataclasses import dataclass

from cpnet_lab.reproduction.published import PAPER_OPTIMUM
from cpnet_lab.reproduction.reconstruction import SUBJECT
from cpnet_lab.reproduction.search import TARGETS
from cpnet_lab.reproduction.sources import load_data, recorded_trajectories
from cpnet_lab.reproduction.subject import human_likeness, summarise

__all__ = ["SubjectTargets", "subject_targets"]


@dataclass
class SubjectTargets:
    """The three targets of the judged data set, computed from the recordings.

    Attributes
    ----------
    summary : JudgmentSummary
        Optimum wins, agreement, log-likelihood, its percentile, Kendall tau.
    frame : pandas.DataFrame
        One row per trajectory: code, human-likeness (mm), wins.
    fitted_scale : float
        Maximum-likelihood noise scale of the judgments, mm.
    source : str
        Where the trajectories came from (``"raw"`` or ``"simulated"``).
    """

    summary: object
    frame: object
    fitted_scale: float
    source: str

    def table(self):
        """The targets as a DataFrame: value, target, met."""
        import pandas as pd

        s = self.summary
        return pd.DataFrame({
            "value": [s.optimum_wins, round(s.agreement, 4), round(s.percentile, 1)],
            "target": [f">= {TARGETS['optimum_wins']} of 9", f">= {TARGETS['agreement']:.0%}",
                       f">= {TARGETS['percentile']:g}th percentile"],
            "met": [s.optimum_wins >= TARGETS["optimum_wins"], s.agreement >= TARGETS["agreement"],
                    s.percentile >= TARGETS["percentile"]],
        }, index=["optimum wins", "agreement with human-likeness", "log-likelihood percentile"])


def subject_targets(source: str = "auto", directory=None, draws: int = 2000, seed: int = 0) -> SubjectTargets:
    """Human-likeness of each recording and the three targets of the judgments.

    Parameters
    ----------
    source : {"auto", "raw", "simulated"}
        Where the recordings come from (:func:`cpnet_lab.reproduction.sources.recorded_trajectories`).
    directory : path, optional
    draws, seed : int
        Simulated subjects for the log-likelihood percentile.

    Returns
    -------
    SubjectTargets
    """
    import numpy as np
    import pandas as pd

    recorded = recorded_trajectories(source, directory)
    data = load_data(recorded.source, directory) if recorded.source == "raw" else load_data("dataset")
    h = np.array([human_likeness(t) for t in recorded.trajectories])
    index = {n: k for k, n in enumerate(recorded.names)}
    judgments = [(index[b], index[w]) for b, w in data.judgments]
    summary = summarise(SUBJECT, h, judgments, recorded.patterns.index(PAPER_OPTIMUM), draws, seed)
    wins_of = np.bincount([b for b, _ in judgments], minlength=len(h))
    frame = pd.DataFrame({"code": list(recorded.patterns), "human-likeness (mm)": np.round(h, 2),
                          "wins": wins_of}, index=pd.Index(recorded.names, name="trajectory"))
    return SubjectTargets(summary, frame, SUBJECT.fit(h, judgments).scale, recorded.source)
