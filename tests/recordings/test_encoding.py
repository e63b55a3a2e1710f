"""Fig. 5 encoding, pattern strings and Table 1."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from cpnet_lab.recordings import encoding
from cpnet_lab.errors import EncodingError

TARGET = np.array([0.3, 0.05, 0.4])


def _trajectory(fractions, lateral=0.0):
    """Points at the given fractions of the target, pushed sideways by ``lateral``."""
    f = np.concatenate([[0.0], fractions, [1.0]])
    side = np.array([0.0, 1.0, 0.0]) * lateral * np.sin(np.pi * f)[:, None]
    return f[:, None] * TARGET[None, :] + side


def test_reference_line_splits_origin_to_target():
    ref = encoding.reference_line(TARGET)
    assert ref.shape == (11, 3)
    assert ref[0] == pytest.approx(0) and ref[-1] == pytest.approx(TARGET)
    assert np.linalg.norm(ref, axis=1) == pytest.approx(np.linspace(0, 1, 11) * np.linalg.norm(TARGET))


def test_paper_examples_by_construction():
    grid = np.linspace(0.1, 0.9, 9)
    late = grid - 0.04
    late[6:] = grid[6:] + 0.04
    assert encoding.pattern_to_string(encoding.encode(_trajectory(late))) == "000000111"
    early = grid + 0.04
    early[5:] = grid[5:] - 0.04
    assert encoding.pattern_to_string(encoding.encode(_trajectory(early))) == "111110000"
    # a path bowed away from the line at uniform pace: every passing point is farther out
    assert encoding.pattern_to_string(encoding.encode(_trajectory(grid, lateral=0.1))) == "111111111"


def test_points_on_the_reference_are_zero():
    assert encoding.encode(encoding.reference_line(TARGET)).tolist() == [0] * 9


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 1), min_size=9, max_size=9))
def test_any_pattern_is_encoded_back(bits):
    grid = np.linspace(0.1, 0.9, 9)
    fractions = grid + np.where(np.array(bits) == 1, 0.03, -0.03)
    assert encoding.encode(_trajectory(fractions)).tolist() == bits


def test_point_profile_columns():
    traj = _trajectory(np.linspace(0.1, 0.9, 9) + 0.02)
    profile = encoding.point_profile(traj)
    assert list(profile.index) == list(range(11)) and profile.index.name == "P"
    assert profile["Q"].iloc[-1] == pytest.approx(np.linalg.norm(TARGET))
    assert profile["bit"].iloc[0] == -1 and profile["bit"].iloc[-1] == -1
    margins = encoding.encoding_margins(traj)
    assert np.all(margins > 0)


def test_pattern_strings_round_trip_and_all_patterns():
    patterns = encoding.all_patterns()
    assert patterns.shape == (512, 9)
    assert len({encoding.pattern_to_string(p) for p in patterns}) == 512
    assert encoding.pattern_to_string(patterns[7]) == "000000111"
    for p in patterns[::37]:
        assert np.array_equal(encoding.string_to_pattern(encoding.pattern_to_string(p)), p)
    assert encoding.string_to_pattern("[0, 0, 0, 0, 0, 0, 1, 1, 1]").tolist() == [0] * 6 + [1] * 3


def test_encoding_bad_input():
    good = _trajectory(np.linspace(0.1, 0.9, 9))
    with pytest.raises(EncodingError, match="shape"):
        encoding.encode(good[:10])
    bad = good.copy()
    bad[3, 1] = np.nan
    with pytest.raises(EncodingError, match="NaN"):
        encoding.encode(bad)
    with pytest.raises(EncodingError, match="target .* equals the origin"):
        encoding.encode(np.zeros((11, 3)))
    with pytest.raises(EncodingError, match="D0"):
        encoding.encode(good + np.array([0.0, 0.0, 2.5]))
    with pytest.raises(EncodingError, match="9 characters"):
        encoding.string_to_pattern("0101")
    with pytest.raises(EncodingError, match="only 0 and 1"):
        encoding.pattern_to_string([0, 1, 2, 0, 0, 0, 0, 0, 0])
    before = good.copy()
    encoding.encode(good)
    assert np.array_equal(before, good)


def test_table1_from_ranking_and_paper_erratum():
    table = encoding.track_data_table(encoding.PAPER_PATTERNS, encoding.PAPER_RANKING)
    codes = ["".join(str(v) for v in row) for row in table[[f"P{i}" for i in range(1, 10)]].to_numpy()]
    assert table["tag"].tolist() == ["T_g1", "T_g2", "T_g3", "T_b1", "T_b2", "T_b3"]
    assert codes == ["000000111", "000000111", "111111111", "111111111", "111110000", "111110000"]
    printed = encoding.paper_table1()
    printed_codes = ["".join(str(v) for v in row) for row in printed[[f"P{i}" for i in range(1, 10)]].to_numpy()]
    differs = [t for t, a, b in zip(table["tag"], codes, printed_codes) if a != b]
    assert differs == ["T_g2", "T_b3"]
    with pytest.raises(EncodingError, match="no pattern"):
        encoding.track_data_table(encoding.PAPER_PATTERNS, ["T1", "T9"])


@pytest.mark.parametrize("call, argument", [
    (lambda: encoding.encode("abc"), "trajectory"),
    (lambda: encoding.encode([[0, 0, 0], [1, 2]]), "trajectory"),
    (lambda: encoding.encode(np.zeros((11, 2))), r"trajectory .*\(11, 3\)"),
    (lambda: encoding.point_profile("abc", name="T7.json"), "T7.json"),
    (lambda: encoding.reference_line("abc"), "target"),
    (lambda: encoding.reference_line([1.0, 2.0]), r"target must have shape \(3,\)"),
    (lambda: encoding.reference_line([1.0, 2.0, 3.0], n_points=1), "n_points"),
])
def test_non_numeric_or_misshapen_input_raises_named_encoding_error(call, argument):
    with pytest.raises(EncodingError, match=argument):
        call()
