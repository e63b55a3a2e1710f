"""Bad-input catalogue of the learning stage: each case names the error class and the value.

Thresholds must be real numbers (strings are refused, not converted; booleans are not
numbers), outcome values are the integers 0 and 1, scores are finite real numbers, and a
CPT too large to allocate is refused before any allocation.
"""

import re
from fractions import Fraction

import numpy as np
import pytest

from cpnet_lab import learning as L
from cpnet_lab.errors import CpnetLabError, LearningError, PreferenceError
from cpnet_lab.learning import PreferenceDatabase

DB = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
OUTCOMES = ["011", "001", "111"]
WIDE = PreferenceDatabase.from_pairs([("0" * 26, "1" * 26), ("1" * 26, "0" + "1" * 25)])




CASES = [
    # (id, call, error class, text the message must contain)
    ("alpha1 string", lambda: L.learn_cpnet(DB, "0.5", 0.7), LearningError, "'0.5'"),
    ("alpha2 string", lambda: L.learn_cpnet(DB, 0.5, "0.7"), LearningError, "alpha2"),
    ("alpha1 bool", lambda: L.learn(DB, True, 0.7), LearningError, "True"),
    ("alpha2 numpy bool", lambda: L.learn(DB, 0.5, np.bool_(False)), LearningError, "False"),
    ("alpha1 None", lambda: L.learn(DB, None, 0.7), LearningError, "None"),
    ("alpha1 NaN", lambda: L.learn(DB, float("nan"), 0.7), LearningError, "nan"),
    ("alpha1 above 1", lambda: L.learn(DB, 1.5, 0.7), LearningError, "1.5"),
    ("alpha2 Fraction below 0", lambda: L.learn(DB, 0.5, Fraction(-1, 3)), LearningError, "-1"),
    ("alpha2 complex", lambda: L.learn(DB, 0.5, 0.7j), LearningError, "0.7j"),
    ("grid value string", lambda: L.alpha_phase_map(DB, [0.1, "0.2"], [0.5]), LearningError,
     "'0.2'"),
    ("edge_threshold string", lambda: L.LearningOptions(edge_threshold="0.6"), LearningError,
     "'0.6'"),
    ("strict as int", lambda: L.LearningOptions(strict=1), LearningError, "strict"),
    ("unknown cycles value", lambda: L.learn(DB, 0.5, 0.7, cycles="ignore"), LearningError,
     "'ignore'"),
    ("unknown option", lambda: L.learn(DB, 0.5, 0.7, colour="red"), LearningError, "colour"),
    ("options not LearningOptions", lambda: L.learn(DB, 0.5, 0.7, {"strict": False}),
     LearningError, "dict"),
    ("database a list", lambda: L.learn_structure([("01", "10")], 0.1, 0.5), LearningError,
     "list"),
    ("pair reading", lambda: L.EvidenceCounts(DB, "both"), LearningError, "'both'"),
    ("unknown CPT parent", lambda: L.learn_cpt(DB, {"P1": ["Q"]}), LearningError, "'Q'"),
    ("CPT parents None", lambda: L.learn_cpt(DB, None), LearningError, "NoneType"),
    ("CPT parents a string", lambda: L.learn_cpt(DB, {"P1": "P2"}), LearningError, "'P2'"),
    ("scores with a string", lambda: PreferenceDatabase.from_scores(OUTCOMES, ["3", 1, 2]),
     PreferenceError, "'3'"),
    ("scores with None", lambda: PreferenceDatabase.from_scores(OUTCOMES, [1, None, 2]),
     PreferenceError, "score 1"),
    ("scores with a bool", lambda: PreferenceDatabase.from_scores(OUTCOMES, [1, 2, True]),
     PreferenceError, "True"),
    ("scores infinite", lambda: PreferenceDatabase.from_scores(OUTCOMES, [1, float("inf"), 2]),
     PreferenceError, "inf"),
    ("scores a string", lambda: PreferenceDatabase.from_scores(OUTCOMES, "312"),
     PreferenceError, "'312'"),
    ("scores None", lambda: PreferenceDatabase.from_scores(OUTCOMES, None), PreferenceError,
     "None"),
    ("ranking None", lambda: PreferenceDatabase.from_ranking(None), PreferenceError, "None"),
    ("ranking a string", lambda: PreferenceDatabase.from_ranking("0110"), PreferenceError,
     "'0110'"),
    ("ranking an int", lambda: PreferenceDatabase.from_ranking(5), PreferenceError, "5"),
    ("outcome of bools", lambda: L.as_outcome([True, False, True]), PreferenceError, "True"),
    ("outcome bool array", lambda: L.as_outcome(np.array([True, False])), PreferenceError,
     "bool"),
    ("outcome of digit strings", lambda: L.as_outcome(["0", "1"]), PreferenceError, "'0'"),
    ("outcome with None", lambda: L.as_outcome([0, None, 1]), PreferenceError, "None"),
    ("mapping outcome with a bool", lambda: L.as_outcome({"A": True, "B": 0}, attributes="AB"),
     PreferenceError, "True"),
    ("pair with a bool value", lambda: PreferenceDatabase.from_pairs([("01", [1, True])]),
     PreferenceError, "True"),
    ("database None", lambda: PreferenceDatabase(None, None), PreferenceError, "None"),
    ("cyclic_triples limit string", lambda: DB.cyclic_triples("3"), PreferenceError, "'3'"),
]


@pytest.mark.parametrize("call, error, text", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_names_the_value(call, error, text):
    with pytest.raises(error, match=re.escape(text)) as raised:
        call()
    assert isinstance(raised.value, CpnetLabError)


def test_a_cpt_too_large_to_allocate_is_refused_at_once(time_limit):
    """25 parents would be 2 ** 25 rows of counts: refused before any allocation."""
    parents = {"P1": [f"P{i}" for i in range(2, 27)]}
    with pytest.raises(LearningError, match=r"'P1' has 25 parents.*MAX_PARENTS = 20"):
        L.learn_cpt(WIDE, parents)


def test_intransitive_judgments_are_accepted_and_reported():
    """People make intransitive judgments: the database keeps them and says so."""
    db = PreferenceDatabase.from_pairs([("001", "010"), ("010", "100"), ("100", "001"),
                                        ("001", "111"), ("111", "100")])
    assert len(db) == 5
    assert db.n_cyclic_triples == 2
    assert db.cyclic_triples(5) == [("001", "010", "100"), ("001", "111", "100")]
    assert "2 cyclic triples (e.g. 001 ≻ 010 ≻ 100 ≻ 001)" in repr(db)
    assert "intransitive: 2 cyclic triples" in db.summary()
    assert L.learn(db, 0.1, 0.5).structure is not None          # and the learner accepts them
