"""Bad-input catalogue of the planning stage: each case gives a PlanningError naming the value, or a per-code status."""


import numpy as np
import pytest

from cpnet_lab.errors import CpnetLabError, PlanningError
from cpnet_lab.planning import (decode_all_codes, decode_minimum_jerk, decode_outcome, minimum_jerk, replay,
                                save_optimal_trajectory, smooth_path)

TARGET = np.array([-0.05, 0.30, -0.38])
POINTS = np.outer(np.linspace(0.0, 1.0, 11), TARGET)
TRAJECTORIES = POINTS[None]




CASES = [
    # (call, expected message fragment naming the value)
    ("code of 8 digits", lambda: decode_minimum_jerk("00000111", TARGET), "'00000111' must be 9 digits"),
    ("code of 10 values", lambda: decode_minimum_jerk([0] * 10, TARGET), "must have 9 values"),
    ("code with a 2", lambda: decode_minimum_jerk([0, 0, 0, 0, 0, 1, 1, 1, 2], TARGET), r"only 0 and 1, got \[2.0\]"),
    ("code with NaN", lambda: decode_minimum_jerk([0] * 8 + [np.nan], TARGET), r"only 0 and 1, got \[nan\]"),
    ("code of booleans", lambda: decode_minimum_jerk([True] * 9, TARGET), "not booleans or strings"),
    ("margin 0", lambda: decode_minimum_jerk("000001111", TARGET, margin=0.0), "margin must be .* got 0.0"),
    ("margin negative", lambda: decode_minimum_jerk("000001111", TARGET, margin=-0.005), "got -0.005"),
    ("margin NaN", lambda: decode_minimum_jerk("000001111", TARGET, margin=float("nan")), "got nan"),
    ("margin as a string", lambda: decode_minimum_jerk("000001111", TARGET, margin="5"), "got '5'"),
    ("margin as a bool", lambda: decode_all_codes(TARGET, margin=True), "got True"),
    ("rank-weighted margin 0", lambda: decode_outcome("000001111", TRAJECTORIES, margin=0), "margin must be .* got 0"),
    ("duration 0", lambda: decode_minimum_jerk("000001111", TARGET, duration=0.0), "duration must be .* got 0.0"),
    ("duration negative", lambda: decode_all_codes(TARGET, duration=-3.0), "duration must be .* got -3.0"),
    ("duration as a string", lambda: decode_minimum_jerk("000001111", TARGET, duration="3"), "got '3'"),
    ("start equals target", lambda: decode_minimum_jerk("000001111", [0.0, 0.0, 0.0]), "equals the start D0"),
    ("target with NaN", lambda: decode_all_codes([0.0, np.nan, 0.3]), "finite 3-vector"),
    ("target as a string", lambda: decode_minimum_jerk("000001111", "0.3,0.2,0.1"), "string '0.3,0.2,0.1'"),
    ("infeasible code", lambda: decode_minimum_jerk("000001111", TARGET, margin=0.06),
     "code 000001111 at margin 0.06 m: infeasible .* P1"),
    ("shape weight negative", lambda: decode_minimum_jerk("000001111", TARGET, shape_weight=-1.0), "got -1.0"),
    ("shape weight without a shape", lambda: decode_minimum_jerk("000001111", TARGET, shape_weight=10.0),
     "needs a mean_shape"),
    ("unknown solver", lambda: decode_all_codes(TARGET, solver="cvxpy"), "got 'cvxpy'"),
    ("huge rate, smooth_path", lambda: smooth_path(POINTS, rate=1e9), "MAX_SAMPLES = 2,000,000"),
    ("huge rate, straight reach", lambda: minimum_jerk([0, 0, 0], TARGET, duration=3.5, rate=1e12),
     "rate 1000000000000.0 Hz gives 3.5e\\+12 samples"),
    ("huge rate, decoding", lambda: decode_minimum_jerk("000001111", TARGET, rate=1e9), "MAX_SAMPLES"),
    ("replay solver not callable", lambda: replay(smooth_path(POINTS, duration=1.0, rate=20.0), solver="dls"),
     "solver must be callable"),
    ("CSV name with a path", lambda: save_optimal_trajectory(smooth_path(POINTS, duration=1.0, rate=20.0), "../x"),
     r"'\.\./x' must be letters"),
]


@pytest.mark.parametrize("call, fragment", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_raises_a_planning_error_naming_the_value(time_limit, call, fragment):
    with pytest.raises(PlanningError, match=fragment) as info:
        call()
    assert isinstance(info.value, CpnetLabError)


def test_infeasible_codes_get_a_status_not_an_error(time_limit):
    codes = decode_all_codes(TARGET, 3.0, margin=0.06)
    statuses = {c.status for c in codes.values()}
    assert statuses == {"optimal", "infeasible"}
    bad = codes["000000000"]
    assert bad.status == "infeasible" and "P1" in bad.reason and "margin 0.06 m" in bad.reason
