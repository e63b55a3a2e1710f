"""Eq. (6) mean filter, median filter and 11-point resampling."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from cpnet_lab.recordings import filtering
from cpnet_lab.recordings import resampling
from cpnet_lab.errors import InputError
from cpnet_lab.rng import make_rng


def test_mean_filter_matches_eq6_by_hand():
    x = np.array([0.0, 3.0, 6.0, 0.0, 9.0])
    out = filtering.mean_filter(x, radius=1)
    # shrunk at the ends: num(f) counts the frames present
    assert out == pytest.approx([1.5, 3.0, 3.0, 5.0, 4.5])
    others = filtering.mean_filter(x, radius=1, include_center=False)
    assert others == pytest.approx([3.0, 3.0, 1.5, 7.5, 0.0])


def _eq6_literal(x, radius, statistic):
    """The literal eq. (6) loop: each frame's statistic over the 2r+1 frames present around it."""
    x = np.asarray(x, dtype=float)
    return np.array([statistic(x[max(0, k - radius):k + radius + 1], axis=0) for k in range(len(x))])


@settings(max_examples=60, deadline=None)
@given(arrays(float, st.tuples(st.integers(1, 30), st.integers(1, 3)), elements=st.floats(-3, 3)),
       st.integers(0, 12))
def test_scipy_filters_equal_the_literal_eq6_loop(x, radius):
    assert filtering.mean_filter(x, radius) == pytest.approx(_eq6_literal(x, radius, np.mean), abs=1e-12)
    assert filtering.median_filter(x, radius) == pytest.approx(_eq6_literal(x, radius, np.median), abs=1e-12)


def test_why_the_end_frames_are_not_left_to_scipy():
    """No scipy boundary mode shrinks the window as eq. (6)'s num(f) does; the ends differ."""
    from scipy import ndimage

    x = np.array([5.0, 1.0, 2.0, 9.0, 3.0, 0.0, 7.0])
    literal_median = _eq6_literal(x, 2, np.median)
    literal_mean = _eq6_literal(x, 2, np.mean)
    for mode in ("reflect", "nearest", "mirror", "constant", "wrap"):
        assert not np.allclose(ndimage.median_filter(x, size=5, mode=mode), literal_median), mode
        assert not np.allclose(ndimage.uniform_filter1d(x, 5, mode=mode), literal_mean), mode
        assert ndimage.median_filter(x, size=5, mode=mode)[2:-2] == pytest.approx(literal_median[2:-2])
    assert filtering.median_filter(x, 2) == pytest.approx(literal_median)
    assert filtering.mean_filter(x, 2) == pytest.approx(literal_mean)


def test_mean_filter_radius_zero_and_constant_signal():
    x = make_rng(0).normal(size=(20, 3))
    assert np.array_equal(filtering.mean_filter(x, 0), x)
    flat = np.tile([0.1, -0.2, 2.5], (15, 1))
    assert filtering.mean_filter(flat, 4) == pytest.approx(flat)
    assert filtering.median_filter(flat, 4) == pytest.approx(flat)


def test_median_filter_removes_a_spike_the_mean_smears():
    x = np.zeros((21, 3))
    x[10] = [0.08, 0.0, 0.0]
    med = filtering.median_filter(x, 3)
    mean = filtering.mean_filter(x, 3)
    assert np.abs(med).max() == 0.0
    assert mean[7:14, 0] == pytest.approx(np.full(7, 0.08 / 7))


def test_median_filter_by_hand_and_at_edges():
    x = np.array([5.0, 1.0, 2.0, 9.0, 3.0])
    assert filtering.median_filter(x, 1) == pytest.approx([3.0, 2.0, 2.0, 3.0, 6.0])


def test_filters_do_not_mutate_input():
    x = make_rng(1).normal(size=(30, 3))
    before = x.copy()
    for method in filtering.FILTERS:
        filtering.apply_filter(x, method, 2)
    assert np.array_equal(x, before)


@settings(max_examples=40, deadline=None)
@given(arrays(float, st.tuples(st.integers(1, 40), st.just(3)), elements=st.floats(-2, 2)),
       st.integers(0, 6))
def test_filters_stay_within_the_local_range(x, radius):
    for out in (filtering.mean_filter(x, radius), filtering.median_filter(x, radius)):
        assert out.shape == x.shape
        for k in range(len(x)):
            window = x[max(0, k - radius):k + radius + 1]
            assert np.all(out[k] >= window.min(axis=0) - 1e-12)
            assert np.all(out[k] <= window.max(axis=0) + 1e-12)


def test_filter_bad_input():
    with pytest.raises(InputError, match="radius"):
        filtering.mean_filter(np.zeros((5, 3)), -1)
    with pytest.raises(InputError, match="radius"):
        filtering.median_filter(np.zeros((5, 3)), 1.5)
    with pytest.raises(InputError, match="NaN"):
        filtering.mean_filter(np.array([[0, 0, 0], [np.nan, 0, 0]]), 1)
    with pytest.raises(InputError, match="unknown filter"):
        filtering.apply_filter(np.zeros((5, 3)), "gauss")
    with pytest.raises(InputError, match="shape"):
        filtering.mean_filter(np.zeros((0, 3)), 1)


def test_resample_time_uniform_on_a_line():
    t = np.linspace(0.0, 3.0, 91)
    p = np.column_stack([t ** 2, np.zeros_like(t), -t])
    out = resampling.resample(t, p)
    grid = np.linspace(0, 3, 11)
    assert out.shape == (11, 3)
    assert out[:, 2] == pytest.approx(-grid)
    assert out[:, 0] == pytest.approx(grid ** 2, abs=2e-3)
    assert np.array_equal(out[0], p[0]) and np.array_equal(out[-1], p[-1])


def test_resample_arc_length_is_uniform_in_path_length():
    t = np.linspace(0.0, 1.0, 201)
    s = t ** 3  # very non-uniform speed along a straight line
    p = np.column_stack([s, 2 * s, np.zeros_like(s)])
    out = resampling.resample(t, p, method="arc_length")
    steps = np.linalg.norm(np.diff(out, axis=0), axis=1)
    assert steps == pytest.approx(np.full(10, np.sqrt(5) / 10), rel=1e-6)
    timed = resampling.resample(t, p, method="time")
    assert not np.allclose(timed, out)


def test_resample_handles_repeated_positions_in_arc_length():
    t = np.arange(12.0)
    p = np.zeros((12, 3))
    p[6:, 0] = np.arange(6.0)
    out = resampling.resample(t, p, method="arc_length")
    assert out[-1, 0] == 5.0 and out[0, 0] == 0.0


def test_resample_bad_input():
    t = np.arange(10.0)
    with pytest.raises(InputError, match="too few"):
        resampling.resample(t, np.zeros((10, 3)))
    t = np.arange(12.0)
    t[5] = t[4]
    with pytest.raises(InputError, match="increase strictly"):
        resampling.resample(t, make_rng(0).normal(size=(12, 3)))
    with pytest.raises(InputError, match="zero path length"):
        resampling.resample(np.arange(12.0), np.zeros((12, 3)), method="arc_length")
    with pytest.raises(InputError, match="unknown resampling"):
        resampling.resample(np.arange(12.0), np.zeros((12, 3)), method="space")


@pytest.mark.parametrize("call, argument", [
    (lambda: filtering.median_filter("abc"), "positions"),
    (lambda: filtering.mean_filter([[1, 2], [3]]), "positions"),
    (lambda: filtering.apply_filter("abc", "none"), "positions"),
    (lambda: filtering.mean_filter(np.zeros((4, 3, 2))), "positions"),
    (lambda: resampling.resample("abc", np.zeros((12, 3))), "times"),
    (lambda: resampling.resample(np.arange(12.0), [[0, 0, 0], [1, 2]]), "positions"),
    (lambda: resampling.resample(np.arange(12.0), np.zeros(12)), "positions"),
    (lambda: resampling.resample_times("abc"), "times"),
    (lambda: resampling.resample_times([0.0, 1.0], n_points=1), "n_points"),
])
def test_non_numeric_or_misshapen_input_raises_named_input_error(call, argument):
    with pytest.raises(InputError, match=argument):
        call()


def test_filters_and_resampling_do_not_modify_their_input():
    x = make_rng(4).normal(size=(15, 3))
    before = x.copy()
    filtering.mean_filter(x, 0)[0, 0] = 99.0
    filtering.median_filter(x, 0)[0, 0] = 99.0
    resampling.resample(np.arange(15.0), x)
    assert np.array_equal(x, before)
