"""Minimum-jerk generator, virtual Kinect, guaranteed pattern, reachability."""

import json

import numpy as np
import pytest

from cpnet_lab.recordings import encoding
from cpnet_lab import arm
from cpnet_lab.recordings import preprocessing
from cpnet_lab.recordings import readers as recording
from cpnet_lab.synthetic import simulate
from cpnet_lab.errors import CpnetLabError, InputError
from cpnet_lab.rng import make_rng


def test_minimum_jerk_two_knots_is_the_classic_quintic():
    f = simulate.minimum_jerk_through([0.0, 2.0], [[0.0], [1.0]])
    t = np.linspace(0, 2, 41)
    s = t / 2
    assert f(t)[:, 0] == pytest.approx(10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5, abs=1e-12)
    assert f([-1.0, 3.0])[:, 0] == pytest.approx([0.0, 1.0])


def test_minimum_jerk_through_via_points_is_smooth_and_interpolates():
    knots_t = [0.0, 0.4, 1.1, 2.0]
    knots_p = np.array([[0.0, 0.0], [0.1, 0.3], [0.5, 0.2], [1.0, 0.0]])
    f = simulate.minimum_jerk_through(knots_t, knots_p)
    assert f(knots_t) == pytest.approx(knots_p, abs=1e-10)
    dt = 1e-4
    for knot in knots_t[1:-1]:       # velocity and acceleration continuous across a via point
        left, right = f([knot - 2 * dt, knot - dt, knot]), f([knot, knot + dt, knot + 2 * dt])
        v_left, v_right = (left[2] - left[1]) / dt, (right[1] - right[0]) / dt
        assert v_left == pytest.approx(v_right, abs=1e-2)
    with pytest.raises(InputError, match="increase strictly"):
        simulate.minimum_jerk_through([0.0, 0.0, 1.0], knots_p[:3])


def test_placement_maps_shoulder_frame_to_kinect_frame():
    placement = simulate.KinectPlacement()
    forward = placement.to_camera([[1.0, 0.0, 0.0]])[0] - placement.shoulder_in_camera
    left = placement.to_camera([[0.0, 1.0, 0.0]])[0] - placement.shoulder_in_camera
    up = placement.to_camera([[0.0, 0.0, 1.0]])[0] - placement.shoulder_in_camera
    assert forward == pytest.approx([0, 0, -1])     # towards the camera
    assert left == pytest.approx([-1, 0, 0])        # subject's left is the camera's right
    assert up == pytest.approx([0, 1, 0])
    assert np.linalg.det(placement.rotation) == pytest.approx(1.0)
    points = make_rng(0).normal(size=(5, 3))
    assert placement.to_shoulder(placement.to_camera(points)) == pytest.approx(points)
    assert 2.0 <= placement.distance <= 3.0


def test_noise_model_is_within_the_papers_error():
    assert 0.015 <= simulate.KinectNoise().rms_error() <= 0.03
    assert simulate.NO_NOISE.rms_error() == 0.0


@pytest.mark.slow
@pytest.mark.parametrize("code", ["000000111", "111110000", "111111111"])
def test_requested_pattern_is_guaranteed_and_deterministic(code):
    first = simulate.simulate_reach(code, seed=11)
    again = simulate.simulate_reach(code, seed=11)
    assert first.to_json() == again.to_json()
    assert encoding.pattern_to_string(encoding.encode(first.trajectory)) == code
    frame = recording.read_azure_document(json.loads(first.to_json()), source="sim")
    assert encoding.pattern_to_string(encoding.encode(preprocessing.process_frame(frame).trajectory)) == code
    assert (~frame["tracked"]).sum() > 0            # Kinect-like tracking loss
    other = simulate.simulate_reach(code, seed=12)
    assert other.to_json() != first.to_json()


def test_simulated_document_follows_the_offline_processor_layout(tmp_path):
    sim = simulate.simulate_reach("000000111", seed=5, name="demo")      # a brisk code: planned in ~0.2 s
    doc = sim.document
    assert doc["joint_names"] == list(recording.AZURE_JOINT_NAMES)
    tracked = [f for f in doc["frames"] if f["bodies"]]
    assert all(len(f["bodies"][0]["joint_positions"]) == 32 for f in tracked)
    stamps = [f["timestamp_usec"] for f in doc["frames"]]
    assert np.all(np.diff(stamps) > 0) and np.median(np.diff(stamps)) == pytest.approx(1e6 / 30, abs=1)
    assert 4.5 <= (stamps[-1] - stamps[0]) * 1e-6 <= 6.0
    # millimetres, depth axes: the wrist hangs below the camera (Y down positive), ~2.5 m away
    wrist = np.array(tracked[0]["bodies"][0]["joint_positions"][14])
    assert 2300 < wrist[2] < 2700 and wrist[1] > 0
    path = sim.write(tmp_path / "demo.json")
    with pytest.raises(InputError, match="exists"):
        sim.write(path)


def test_noise_free_plan_is_reachable_and_starts_at_rest():
    plan = simulate.plan_reach("000000111")
    assert plan.wrist[0] == pytest.approx(simulate.rest_wrist())
    assert np.linalg.norm(plan.wrist, axis=1).max() <= arm.UPPER_ARM_LENGTH + arm.FOREARM_LENGTH + 1e-9
    assert simulate.arm_reachable(plan.wrist[::6]).all()
    assert not simulate.arm_reachable([[0.0, 0.0, -0.7], [0.0, 0.0, -0.05]], use_ik=False).any()


SAMPLE = [encoding.pattern_to_string(p) for p in encoding.all_patterns()[make_rng(3).choice(512, 12, replace=False)]]


@pytest.mark.slow
@pytest.mark.parametrize("code", SAMPLE + ["000010000", "111101111", "010000000", "011111111", "010101011"])
def test_round_trip_on_a_seeded_sample(code):
    """Every sampled pattern (and the slow-start / slow-finish ones) round-trips: no refusals."""
    sim = simulate.simulate_reach(code, seed=1)
    assert sim.pattern == code
    frame = recording.read_azure_document(json.loads(sim.to_json()), source="sim")
    reach = preprocessing.process_frame(frame)
    assert encoding.pattern_to_string(encoding.encode(reach.trajectory)) == code
    assert reach.trajectory == pytest.approx(sim.trajectory)


@pytest.mark.slow
@pytest.mark.parametrize("code", ["000010000", "111111111", "101010101"])
def test_plan_is_detected_where_planned_and_keeps_the_protocol(code):
    plan = simulate.plan_reach(code)
    clean = simulate._frames_from_positions(plan.times, simulate.KinectPlacement().to_camera(plan.wrist))
    reach = preprocessing.process_frame(clean)
    assert reach.segment.start_time == pytest.approx(plan.reach_start)
    assert reach.segment.end_time == pytest.approx(plan.reach_start + plan.duration)
    motion = plan.knot_times[-1] - plan.knot_times[0]     # the 15-frame smoothing sees motion ~0.1 s early
    assert 3.0 <= plan.duration <= 4.0 and 2.8 <= motion <= 4.2
    for threshold in (0.04, 0.06):         # the whole speed band is crossed within a frame at both ends
        band = preprocessing.process_frame(clean, speed_threshold=threshold).segment
        assert abs(band.start - reach.segment.start) <= 1 and abs(band.end - reach.segment.end) <= 1
    moving = np.flatnonzero(np.linalg.norm(np.diff(plan.wrist, axis=0), axis=1) > 1e-9)
    assert plan.times[moving[0] + 1] > plan.knot_times[0]      # at rest until the onset
    assert plan.times[moving[-1]] < plan.knot_times[-1]        # at rest from the arrival on
    margins = encoding.encoding_margins(plan.clean_trajectory) / (np.linalg.norm(plan.clean_trajectory[-1]) / 10)
    assert np.all(np.where(encoding.string_to_pattern(code) == 1, margins, -margins) > 0.3)


def test_minimum_jerk_with_end_velocity_joins_rest_to_motion():
    f = simulate.minimum_jerk_through([0.0, 0.5], [[0.0], [0.03]], end_velocity=[0.12])
    dt = 1e-5
    assert f([0.5])[0, 0] == pytest.approx(0.03)
    assert (f([0.5])[0, 0] - f([0.5 - dt])[0, 0]) / dt == pytest.approx(0.12, rel=1e-3)
    assert (f([dt])[0, 0] - f([0.0])[0, 0]) / dt == pytest.approx(0.0, abs=1e-6)


def test_write_recordings_checks_names(tmp_path):
    with pytest.raises(InputError, match="unique"):
        simulate.write_recordings(["111111111"] * 2, ["a", "a"], 0, tmp_path)
    with pytest.raises(InputError, match="letters"):
        simulate.write_recordings(["111111111"], ["../x"], 0, tmp_path)
    made = simulate.write_recordings(["000000111"], ["t1"], 0, tmp_path)
    assert (tmp_path / "t1.json").is_file() and made["t1"].pattern == "000000111"


@pytest.mark.slow
def test_data_raw_cannot_be_written_through_the_public_api(tmp_path, monkeypatch):
    monkeypatch.setenv("CPNET_LAB_DATA", str(tmp_path / "data"))
    raw = tmp_path / "data" / "raw"
    (raw / "sub").mkdir(parents=True)
    made = simulate.simulate_reach("101010101", seed=5)
    for target in (raw / "zz_test.json", raw / "sub" / "zz.json", tmp_path / "data" / "raw" / ".." / "raw" / "z.json"):
        with pytest.raises(InputError, match="data/raw/ .* is immutable"):
            made.write(target)
    with pytest.raises(InputError, match="immutable"):
        simulate.write_recordings(["101010101"], ["zz"], 5, raw)
    assert not any(raw.rglob("*.json"))
    assert made.write(raw / "zz_test.json", allow_raw=True).is_file()     # what make_raw_data.py does
    assert made.write(tmp_path / "elsewhere.json").is_file()


def test_arm_reachable_documents_and_checks_its_tolerances():
    upper, fore = simulate._arm_lengths()
    outer = upper + fore
    just_out = np.array([[outer + 0.5e-6, 0.0, 0.0], [outer + 2e-6, 0.0, 0.0]])
    assert simulate.arm_reachable(just_out, use_ik=False).tolist() == [True, False]     # 1 µm slack
    assert simulate.arm_reachable(just_out, use_ik=False, tolerance=1e-5).tolist() == [True, True]
    assert simulate.arm_reachable([0.0, 0.0, -outer], use_ik=False).tolist() == [True]   # (3,) accepted
    for bad in (np.zeros((2, 6)), np.zeros((4,)), [[np.nan, 0.0, 0.0]]):
        with pytest.raises(InputError, match=r"shape \(n, 3\)"):
            simulate.arm_reachable(bad)
    assert "ik_residual" in simulate.arm_reachable.__doc__ and "1 µm" in simulate.arm_reachable.__doc__
