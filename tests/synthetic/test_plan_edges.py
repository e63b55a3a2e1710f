"""The planner's fast edge bisection: same paths, speeds, frames and plans as the exact computation."""

import numpy as np
import pytest

from cpnet_lab.arm.minimum_jerk import minimum_jerk_samples, minimum_jerk_spline
from cpnet_lab.errors import InputError
from cpnet_lab.rng import make_rng
from cpnet_lab.synthetic import edges, plan
from cpnet_lab.synthetic.grid import FULL_GRID, margin_under
from cpnet_lab.synthetic.sensor import KinectPlacement, _arm_lengths, rest_wrist


def test_closed_form_quintic_spline_matches_the_scipy_minimum_jerk_spline():
    """The Hermite-form spline is the clamped quintic of minimum_jerk_spline, to 1e-12 of the path's size."""
    rng = make_rng(4)
    for knots in (2, 3, 5, 11, 12):
        for _ in range(20):
            knot_times = np.cumsum(rng.uniform(0.07, 0.5, knots))
            knot_points = rng.normal(scale=0.3, size=(knots, 3))
            v0, v1 = rng.normal(scale=0.2, size=(2, 3))
            times = np.linspace(knot_times[0], knot_times[-1], 97)
            exact = minimum_jerk_spline(knot_times, knot_points, v0, v1)(times)
            fast = minimum_jerk_samples(knot_times, knot_points, times, v0, v1)
            assert np.abs(fast - exact).max() <= 1e-12 * max(1.0, np.abs(exact).max())
    batch = minimum_jerk_samples(np.stack([knot_times, knot_times + 1.0]), np.stack([knot_points, -knot_points]),
                                 times, np.stack([v0, v0]), np.stack([v1, v1]))
    assert batch[0] == pytest.approx(minimum_jerk_samples(knot_times, knot_points, times, v0, v1), abs=1e-14)
    assert batch[1] == pytest.approx(minimum_jerk_samples(knot_times + 1.0, -knot_points, times, v0, v1), abs=1e-14)
    clamped = minimum_jerk_samples(knot_times, knot_points, [knot_times[0] - 1, knot_times[-1] + 1], v0, v1)
    assert clamped == pytest.approx(knot_points[[0, -1]], abs=1e-12)
    with pytest.raises(InputError, match="increase strictly"):
        minimum_jerk_samples([0.0, 0.0, 1.0], knot_points[:3], times)


def _geometry():
    """A reach like plan_reach's: 163 frames, detected 1.2–4.4 s, nine passing points off a 0.5 m line."""
    times = np.arange(163) / 30
    start_t, end_t = float(times[36]), float(times[132])
    fractions = np.arange(1, 10) / 10
    instants = start_t + fractions * (end_t - start_t)
    goal = np.array([0.35, 0.1, 0.38])
    via = fractions[:, None] * goal + 0.02 * np.sin(7 * fractions)[:, None] * np.array([0.0, 1.0, -0.3])
    via_r = np.linalg.norm(via, axis=1)
    return times, start_t, end_t, instants, goal, via / via_r[:, None], via_r


PROFILES = {"submovement": (("submovement", 0.3), ("submovement", 0.3)),
            "brisk": (("brisk", 0.12, 0.25), ("brisk", 0.12, 0.3))}
#: (moving values, fixed value of the other edge) in the ranges plan_reach's bisections search
RANGES = {("submovement", "onset"): ((0.12, 0.2, 0.37, 0.6), 0.3),
          ("submovement", "offset"): ((0.12, 0.25, 0.41, 0.6), 0.2),
          ("brisk", "onset"): ((-0.15, -0.02, 0.11, 0.25), 0.04),
          ("brisk", "offset"): ((-0.25, -0.1, 0.03, 0.15), -0.05)}


@pytest.mark.parametrize("kind, side", list(RANGES))
def test_edge_family_gives_the_exact_path_speed_and_frames(kind, side):
    times, start_t, end_t, instants, goal, directions, via_r = _geometry()
    profile, d0, placement = PROFILES[kind], rest_wrist(), KinectPlacement()
    moving, other = RANGES[(kind, side)]
    family = edges.EdgeFamily(side, profile, other, directions * via_r[:, None], instants, start_t, end_t,
                              directions, goal, times)
    operator = edges.speed_operator(times, 7)

    def piece(knot_times, knot_points, start_velocity=None, end_velocity=None):
        return plan.minimum_jerk_through(knot_times, knot_points, start_velocity, end_velocity)(times)

    reach = float(sum(_arm_lengths()))
    for x in moving:
        on_x, off_x = (x, other) if side == "onset" else (other, x)
        _, _, wrist = plan._build_path(profile, on_x, off_x, via_r, directions, instants, times, start_t, end_t,
                                       goal, d0, piece)
        assert plan._inside_reach(d0 + family.path(x)) == pytest.approx(wrist, abs=1e-12)
        exact_speed = plan._plan_speed(times, wrist, placement, {})
        speed = edges.inside_speed(operator, d0, family.path(x), reach)
        assert speed == pytest.approx(exact_speed, abs=1e-11)
        for threshold in (0.04, 0.05, 0.06):
            segment = plan._detected(times, wrist, placement, {"speed_threshold": threshold}, exact_speed)
            assert edges.detect_edges(speed, threshold, 0.05, 5) == (segment.start, segment.end)


def test_speed_operator_is_the_chains_wrist_speed_in_the_camera_frame():
    times, *_ = _geometry()
    rng = make_rng(5)
    wrist = rest_wrist() + np.cumsum(rng.normal(scale=0.004, size=(len(times), 3)), axis=0)
    for radius in (3, 7):
        exact = plan._plan_speed(times, wrist, KinectPlacement(), {"smoothing_radius": radius})
        fast = np.linalg.norm(edges.speed_operator(times, radius) @ wrist, axis=1)
        assert fast == pytest.approx(exact, abs=1e-11)


def test_detect_edges_is_the_chains_run_rule():
    rng = make_rng(6)
    for _ in range(200):
        speed = np.abs(rng.normal(scale=0.06, size=60)) * (rng.random(60) < 0.8)
        from cpnet_lab.recordings import segmentation

        runs = segmentation._runs(speed > max(0.05, 0.05 * speed.max()), 3)
        expected = (int(runs[0][0]), int(runs[-1][1])) if runs else None
        assert edges.detect_edges(speed, 0.05, 0.05, 3) == expected


def _plans_equal(a, b):
    return all(np.array_equal(getattr(a, name), getattr(b, name))
               for name in ("knot_times", "knot_points", "wrist", "clean_trajectory", "times"))


def test_fast_tries_plan_the_same_reach_as_exact_ones(monkeypatch):
    """Every try of the bisection detected on the exact path gives the same plan, bit for bit."""
    fast = plan.plan_reach("001110111")
    monkeypatch.setattr(plan, "_FAST_TRIES", False)
    assert _plans_equal(fast, plan.plan_reach("001110111"))


@pytest.mark.slow
@pytest.mark.parametrize("code", ["000010000", "010101001"])
def test_fast_tries_plan_the_same_reach_as_exact_ones_with_every_fallback(code, monkeypatch):
    """Codes whose plan goes through the submovement and the brisk candidates (each edge side)."""
    fast = plan.plan_reach(code)
    monkeypatch.setattr(plan, "_FAST_TRIES", False)
    assert _plans_equal(fast, plan.plan_reach(code))


def test_robust_margin_stops_only_when_the_candidate_cannot_be_taken():
    reach = plan.plan_reach("001110111")
    clean = plan._frames_from_positions(reach.times, KinectPlacement().to_camera(reach.wrist))
    grid = FULL_GRID[:6]
    every = [margin_under(clean, "001110111", dict(o)) for o in grid]
    order = list(range(len(grid)))
    assert plan._robust_margin(clean, "001110111", {}, grid, order) == min(every)
    assert order[0] == int(np.argmin(every))          # the lowest setting is tried first next time
    floor = sorted(every)[3]
    stopped = plan._robust_margin(clean, "001110111", {}, grid, list(range(len(grid))), floor)
    assert stopped <= floor
    assert plan._robust_margin(clean, "001110111", {}, grid, list(range(len(grid))), min(every) - 1) == min(every)


@pytest.mark.parametrize("kind, side", list(RANGES))
@pytest.mark.parametrize("shrink", [1.0, 0.97])
def test_edge_speeds_are_the_speeds_of_the_edge_family_paths(kind, side, shrink):
    """Batched window speeds = inside_speed of each path (1e-12 m/s), the same frames; ``shrink`` < 1 puts
    window and body frames beyond the reach sphere, so their pull-back is exercised too."""
    times, start_t, end_t, instants, goal, directions, via_r = _geometry()
    profile, d0 = PROFILES[kind], rest_wrist()
    moving, other = RANGES[(kind, side)]
    family = edges.EdgeFamily(side, profile, other, directions * via_r[:, None], instants, start_t, end_t,
                              directions, goal, times)
    operator = edges.speed_operator(times, 7)
    reach = shrink * float(sum(_arm_lengths()))
    xs = np.linspace(moving[0], moving[-1], 23)
    batched = edges.EdgeSpeeds(family, operator, d0, reach).speeds(xs)
    pulled = 0
    for x, speed in zip(xs, batched):
        path = family.path(x)
        pulled += int((np.linalg.norm(d0 + path, axis=1) > reach).sum())
        exact = edges.inside_speed(operator, d0, path, reach)
        assert speed == pytest.approx(exact, abs=1e-12)
        for threshold in (0.04, 0.05, 0.06):
            assert edges.detect_edges_many(speed[None], threshold, 0.05, 5) == [edges.detect_edges(exact, threshold,
                                                                                                    0.05, 5)]
    assert (pulled > 0) == (shrink < 1)


def test_detect_edges_many_is_detect_edges_per_row():
    rng = make_rng(7)
    for min_frames in (1, 3, 5):
        speeds = np.abs(rng.normal(scale=0.06, size=(300, 40))) * (rng.random((300, 40)) < 0.8)
        assert edges.detect_edges_many(speeds, 0.05, 0.05, min_frames) == [
            edges.detect_edges(row, 0.05, 0.05, min_frames) for row in speeds]


def _stepped(rng, increasing):
    """A monotone integer 'detection' of x in [0, 1] (steps at random places, some thresholds shifted) and
    a batch of it that cannot tell some tries (None)."""
    steps = np.sort(rng.uniform(0, 1, 40))
    shift = {None: 0.0, 0.04: rng.uniform(-0.01, 0.01), 0.06: rng.uniform(-0.01, 0.01)}

    def one(x, threshold=None):
        frame = int(np.searchsorted(steps, x + shift[threshold]))
        return frame if increasing else 40 - frame

    def batch(xs, thresholds):
        return [[None if rng.random() < 0.2 else one(x, c) for x in xs] for c in thresholds]
    return one, batch


def test_batched_bisections_make_the_same_decisions_as_one_try_at_a_time():
    """bisection.solve_monotone / solve_centred give plan._solve_monotone / _solve_centred's results, bit for bit."""
    from cpnet_lab.synthetic import bisection

    rng = make_rng(8)
    for case in range(300):
        increasing = bool(case % 2)
        one, batch = _stepped(rng, increasing)
        want = int(rng.integers(0, 41))
        low, high = sorted(rng.uniform(-0.2, 1.2, 2))
        rounds = int(rng.integers(1, 21))
        expected = plan._solve_monotone(lambda x: one(x), want, low, high, increasing, rounds)
        for depth in (1, 2, 3, 5):
            assert bisection.solve_monotone(batch, one, want, low, high, increasing, rounds, depth) == expected
        expected = plan._solve_centred(one, want, low, high, increasing, band=(0.04, 0.06))
        for depth, end_depth in ((3, 2), (1, 1), (4, 3)):
            assert bisection.solve_centred(batch, one, want, low, high, increasing, band=(0.04, 0.06),
                                           depth=depth, end_depth=end_depth) == expected


def test_a_bisection_that_keeps_going_one_way_asks_its_remaining_rounds_as_one_batch():
    """A wanted frame beyond either end of the bracket: a tree of 3 rounds, then the other 17 at once."""
    from cpnet_lab.synthetic import bisection

    rng = make_rng(9)
    for increasing in (True, False):
        one, _ = _stepped(rng, increasing)
        for want in (-5, 60):
            sizes = []

            def batch(xs, thresholds):
                sizes.append(len(xs))
                return [[one(x, c) for x in xs] for c in thresholds]
            expected = plan._solve_monotone(lambda x: one(x), want, 0.2, 0.8, increasing)
            assert bisection.solve_monotone(batch, one, want, 0.2, 0.8, increasing) == expected
            assert sizes == [7, 17]


@pytest.mark.slow
@pytest.mark.parametrize("code", ["010101011", "111101111", "010000000", "011111111", "101010100"])
def test_fast_tries_plan_the_same_reach_as_exact_ones_on_more_codes(code, monkeypatch):
    """The hard codes of benchmarks/bench_simulate.py and one with a slow start and a quick finish."""
    fast = plan.plan_reach(code)
    monkeypatch.setattr(plan, "_FAST_TRIES", False)
    assert _plans_equal(fast, plan.plan_reach(code))


@pytest.mark.parametrize("side", ["onset", "offset"])
def test_edge_families_share_the_body_set_up_of_their_knot_times(side):
    """A brisk family whose fixed edge takes a value again reuses the body's set-up: same paths and speeds."""
    times, start_t, end_t, instants, goal, directions, via_r = _geometry()
    profile, d0 = PROFILES["brisk"], rest_wrist()
    moving, other = RANGES[("brisk", side)]
    operator, reach, setups = edges.speed_operator(times, 7), float(sum(_arm_lengths())), {}
    xs = np.linspace(moving[0], moving[-1], 9)
    for radii in (via_r, via_r * 1.02, via_r + 0.01):
        arguments = (side, profile, other, directions * radii[:, None], instants, start_t, end_t, directions, goal,
                     times)
        shared, alone = edges.EdgeFamily(*arguments, setups), edges.EdgeFamily(*arguments)
        assert len(setups) == 1
        for x in xs:
            assert shared.path(x) == pytest.approx(alone.path(x), abs=1e-13)
        assert edges.EdgeSpeeds(shared, operator, d0, reach).speeds(xs) == pytest.approx(
            edges.EdgeSpeeds(alone, operator, d0, reach).speeds(xs), abs=1e-13)


def test_the_onset_and_offset_families_of_one_set_of_via_points_share_a_fixed_body():
    times, start_t, end_t, instants, goal, directions, via_r = _geometry()
    profile, setups, via = PROFILES["submovement"], {}, directions * via_r[:, None]
    for side in ("onset", "offset"):
        moving, other = RANGES[("submovement", side)]
        arguments = (side, profile, other, via, instants, start_t, end_t, directions, goal, times)
        shared, alone = edges.EdgeFamily(*arguments, setups), edges.EdgeFamily(*arguments)
        assert len(setups) == 1
        for x in moving:
            assert np.array_equal(shared.path(x), alone.path(x))
