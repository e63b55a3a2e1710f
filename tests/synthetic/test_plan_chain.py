"""The chain on a plan's arrays (synthetic.chain) is process_frame's, bit for bit."""

import numpy as np
import pytest

from cpnet_lab.errors import InputError, RecordingError
from cpnet_lab.recordings import preprocessing
from cpnet_lab.rng import make_rng
from cpnet_lab.synthetic import plan
from cpnet_lab.synthetic.chain import chain_trajectory
from cpnet_lab.synthetic.grid import FULL_GRID
from cpnet_lab.synthetic.sensor import KinectPlacement


@pytest.fixture(scope="module")
def planned():
    return plan.plan_reach("001110111")


def _chain(times, camera, options):
    processed = preprocessing.process_frame(plan._frames_from_positions(times, camera), **options)
    return processed.segment.start, processed.segment.end, processed.trajectory


def _same(found, expected):
    return found[:2] == expected[:2] and np.array_equal(found[2], expected[2])


def test_chain_on_arrays_is_process_frame_under_every_grid_setting(planned):
    camera = KinectPlacement().to_camera(planned.wrist)
    for options in ({}, *FULL_GRID, {"resampling_method": "arc_length"}, {"filter": "none", "n_points": 7}):
        assert _same(chain_trajectory(planned.times, camera, dict(options)), _chain(planned.times, camera, options))


def test_chain_on_arrays_is_process_frame_on_perturbed_plans(planned):
    rng = make_rng(9)
    for _ in range(40):
        wobble = np.cumsum(rng.normal(scale=0.002, size=planned.wrist.shape), axis=0)
        camera = KinectPlacement().to_camera(planned.wrist + wobble * rng.uniform(0, 1))
        options = dict(FULL_GRID[int(rng.integers(len(FULL_GRID)))])
        try:
            expected = _chain(planned.times, camera, options)
        except RecordingError:
            assert chain_trajectory(planned.times, camera, options) is None
            continue
        assert _same(chain_trajectory(planned.times, camera, options), expected)


def test_chain_on_arrays_leaves_what_it_does_not_mirror_to_process_frame(planned):
    camera = KinectPlacement().to_camera(planned.wrist)
    for options in ({"reach": "first"}, {"rest_window_s": 0.4}, {"max_gap_s": None}, {"d0": camera[0]}):
        assert chain_trajectory(planned.times, camera, options) is None
    still = np.repeat(camera[:1], len(camera), axis=0)            # no reach: the chain refuses
    assert chain_trajectory(planned.times, still, {}) is None
    with pytest.raises(RecordingError):
        _chain(planned.times, still, {})
    late = camera.copy()                                          # moving from the first frame: no rest
    late[:60] = camera[60] + np.outer(np.arange(60)[::-1], [0.0, 0.01, 0.0])
    assert chain_trajectory(planned.times, late, {}) is None
    with pytest.raises(RecordingError):
        _chain(planned.times, late, {})
    for bad in ({"filter": "gauss"}, {"radius": -1}, {"n_points": 1}, {"speed_threshold": -0.1}):
        with pytest.raises(InputError) as ours:
            chain_trajectory(planned.times, camera, bad)
        with pytest.raises(InputError) as chains:
            _chain(planned.times, camera, bad)
        assert str(ours.value) == str(chains.value)


def test_robust_margin_on_arrays_is_the_margin_under_every_setting(planned):
    from cpnet_lab.synthetic.grid import margin_under

    camera = KinectPlacement().to_camera(planned.wrist)
    clean = plan._frames_from_positions(planned.times, camera)
    for code in ("001110111", "001110110"):
        every = [margin_under(clean, code, dict(o)) for o in FULL_GRID]
        on_arrays = plan._robust_margin(clean, code, {}, FULL_GRID, list(range(len(FULL_GRID))),
                                        arrays=(planned.times, camera))
        assert on_arrays == min(every)
