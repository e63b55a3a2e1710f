"""Readers, Algorithm 1, segmentation, eq. (3)-(5), the Kinect→shoulder rotation; reader-level bad input."""

import hashlib
import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cpnet_lab.recordings import filtering
from cpnet_lab.recordings import readers as recording
from cpnet_lab.rng import make_rng
from cpnet_lab.errors import CpnetLabError, RecordingError

DATA = Path(__file__).resolve().parents[1] / "data" / "recordings"
REST = np.array([-0.2, -0.1, 2.5])      # fixture wrist at rest, paper's Kinect frame (m)
MOVE = np.array([0.0, 0.3, -0.3])       # fixture reach, up and towards the camera (m)


def _digest(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@pytest.mark.parametrize("name, reader", [
    ("reach_azure.json", recording.read_azure_json),
    ("reach_kinect_v2.csv", recording.read_kinect_v2_csv),
    ("reach_xyz.csv", recording.read_xyz_csv),
])
def test_readers_agree_on_the_same_reach(name, reader):
    frame = reader(DATA / name)
    assert list(frame.columns) == list(recording.COLUMNS)
    assert len(frame) == 75 and frame.attrs["source"].endswith(name)
    assert frame["t"].iloc[0] == 0.0 and frame["t"].iloc[-1] == pytest.approx(74 / 30, abs=1e-5)
    first = frame.loc[frame["tracked"], ["x", "y", "z"]].to_numpy()[0]
    assert first == pytest.approx(REST, abs=1e-4)          # Azure mm / X right / Y down converted
    assert frame.loc[frame["tracked"], ["x", "y", "z"]].to_numpy()[-1] == pytest.approx(REST + MOVE, abs=1e-4)
    assert frame["tracked"].sum() in (73, 74)
    assert frame.loc[~frame["tracked"], "x"].isna().all()


def test_read_recording_detects_format_and_kinect_v2_options():
    assert len(recording.read_recording(DATA / "reach_azure.json")) == 75
    v2 = recording.read_recording(DATA / "reach_kinect_v2.csv")
    assert (~v2["tracked"]).sum() == 2                     # Inferred and NotTracked
    inferred = recording.read_kinect_v2_csv(DATA / "reach_kinect_v2.csv", accept_inferred=True)
    assert (~inferred["tracked"]).sum() == 1
    elbow = recording.read_kinect_v2_csv(DATA / "reach_kinect_v2.csv", joint=9)
    assert elbow["y"].iloc[0] == pytest.approx(REST[1] + 0.25, abs=1e-4)
    assert len(recording.read_recording(DATA / "reach_xyz.csv")) == 75


def test_drop_untracked_counts_skipped_frames():
    frame = recording.read_azure_json(DATA / "reach_azure.json")
    kept = recording.drop_untracked(frame)
    assert len(kept) == 73 and kept.attrs["skipped_frames"] == 2
    assert kept["tracked"].all() and len(frame) == 75      # input untouched


def test_segmentation_finds_the_protocol_reach():
    frames = recording.drop_untracked(recording.read_xyz_csv(DATA / "reach_xyz.csv"))
    segment = recording.segment_reach(frames)
    assert 0.5 < segment.start_time < 0.8 and 1.7 < segment.end_time < 2.0
    assert segment.peak_speed == pytest.approx(1.875 * np.linalg.norm(MOVE) / 1.5, rel=0.1)
    strict = recording.segment_reach(frames, speed_threshold=0.02)
    assert strict.start_time < segment.start_time and strict.end_time > segment.end_time
    d0 = recording.rest_pose(frames, segment)
    assert d0 == pytest.approx(REST, abs=1e-4)
    rel = recording.relative_to_rest(frames[["x", "y", "z"]].to_numpy(), d0)
    assert rel[0] == pytest.approx(0.0, abs=1e-4)


def test_azure_body_selection(tmp_path):
    document = json.loads((DATA / "reach_azure.json").read_text())
    path = tmp_path / "two_bodies.json"
    for entry in document["frames"]:
        if entry["bodies"]:
            other = json.loads(json.dumps(entry["bodies"][0]))
            other["body_id"] = 7
            other["joint_positions"][14] = [0.0, 0.0, 3000.0]
            entry["bodies"].insert(0 if entry["frame_id"] > 5 else 1, other)
    path.write_text(json.dumps(document))
    first = recording.read_azure_json(path)                # follows body 1, seen first
    assert first.loc[first["tracked"], "z"].to_numpy()[0] == pytest.approx(REST[2], abs=1e-4)
    seven = recording.read_azure_json(path, body=7)
    assert seven.loc[seven["tracked"], "z"].to_numpy() == pytest.approx(3.0)
    with pytest.raises(CpnetLabError, match="body"):
        recording.read_azure_json(path, body="tallest")


def test_segmentation_smooths_with_the_eq6_mean():
    from cpnet_lab.recordings import segmentation

    t = np.arange(40) / 30
    positions = make_rng(4).normal(size=(40, 3))
    for radius in (0, 1, 7, 60):
        expected = np.linalg.norm(np.gradient(filtering.mean_filter(positions, radius), t, axis=0), axis=1)
        assert segmentation.wrist_speed(t, positions, radius) == pytest.approx(expected, abs=1e-12)


def test_reader_modules_import_no_later_pipeline_stage():
    import ast
    import inspect

    from cpnet_lab.recordings import azure, csv_readers, jsonstream, segmentation, tidy

    later = {"resampling", "preprocessing", "encoding", "simulate", "metrics", "planning"}
    for module in (recording, azure, csv_readers, jsonstream, tidy, segmentation):
        tree = ast.parse(inspect.getsource(module))
        imported = {node.module.rsplit(".", 1)[-1] for node in ast.walk(tree)
                    if isinstance(node, ast.ImportFrom) and node.module}
        assert not imported & later, (module.__name__, imported & later)
    for name in ("load_trajectory", "process_recording", "process_frame", "ProcessedReach"):
        assert not hasattr(recording, name)


def test_reader_modules_stay_short():
    from cpnet_lab.recordings import azure, csv_readers, jsonstream, segmentation, tidy

    for module in (recording, azure, csv_readers, jsonstream, tidy, segmentation):
        assert len(Path(module.__file__).read_text().splitlines()) <= 700, module.__name__


def test_arm_from_kinect_is_the_subject_facing_the_sensor():
    rotation = recording.ARM_FROM_KINECT
    assert rotation @ rotation.T == pytest.approx(np.eye(3)) and np.linalg.det(rotation) == pytest.approx(1.0)
    assert rotation @ [0, 0, -1] == pytest.approx([1, 0, 0])    # towards the camera = subject's forward
    assert rotation @ [-1, 0, 0] == pytest.approx([0, 1, 0])    # camera's right = subject's left
    assert rotation @ [0, 1, 0] == pytest.approx([0, 0, 1])     # up is up


@pytest.mark.parametrize("name, message", [
    ("bodies_not_list_azure.json", r"frame 1: 'bodies' must be a list.*int 5"),
    ("body_not_object_azure.json", r"frame 1: bodies\[0\] must be an object"),
    ("joint_names_string_azure.json", r"'joint_names' must be a list of joint name strings"),
    ("latin1_azure.json", r"latin1_azure.json: not UTF-8 text"),
    ("latin1_xyz.csv", r"latin1_xyz.csv: not UTF-8 text"),
])
def test_malformed_files_raise_recording_errors_naming_the_file(name, message):
    with pytest.raises(RecordingError, match=message) as caught:
        recording.read_recording(DATA / name)
    assert name in str(caught.value)


def test_bad_reader_arguments_are_input_errors():
    from cpnet_lab.errors import InputError

    with pytest.raises(InputError, match=r"joint must be a Kinect v2 JointType name.*None"):
        recording.read_kinect_v2_csv(DATA / "reach_kinect_v2.csv", joint=None)
    with pytest.raises(InputError, match=r"unknown option\(s\) \['joint'\] for the 'xyz_csv' reader.*"
                                         r"allowed: \['units'"):
        recording.read_recording(DATA / "reach_xyz.csv", joint="x")
    with pytest.raises(InputError, match=r"unknown option\(s\) \['foo'\].*allowed: \['joint'"):
        recording.read_recording(DATA / "reach_azure.json", foo=1)


def test_blank_or_unknown_tracked_cells_are_refused(tmp_path):
    with pytest.raises(RecordingError, match=r"blank_tracked_xyz.csv: row 11: 'tracked' = blank is not 0/1"):
        recording.read_xyz_csv(DATA / "blank_tracked_xyz.csv", tracked_column="tracked")
    lines = (DATA / "reach_xyz.csv").read_text().splitlines()
    words = tmp_path / "words.csv"
    words.write_text("\n".join([lines[0] + ",tracked"] + [line + (",False" if k == 3 or line.endswith(",,,") else ",true")
                                                           for k, line in enumerate(lines[1:])]) + "\n")
    frame = recording.read_xyz_csv(words, tracked_column="tracked")
    assert (~frame["tracked"]).sum() == 2 and not frame["tracked"].iloc[3]
    assert frame["x"].isna().sum() == 2                    # the False row's coordinates are dropped
    yes = tmp_path / "yes.csv"
    yes.write_text("\n".join([lines[0] + ",tracked"] + [line + (",yes" if k == 3 else ",1")
                                                         for k, line in enumerate(lines[1:])]) + "\n")
    with pytest.raises(RecordingError, match=r"row 5: 'tracked' = 'yes'"):
        recording.read_xyz_csv(yes, tracked_column="tracked")


def _outcome(parse, text):
    try:
        return "ok", parse(text)
    except json.JSONDecodeError as exc:
        return "error", exc.msg, exc.pos


def _streamed(text):
    from cpnet_lab.recordings import jsonstream

    frames = []
    document, streamed = jsonstream.parse_streaming(text, "frames", lambda k, v: frames.append(v),
                                                    on_start=frames.clear)
    if streamed:
        document["frames"] = frames
    return document


@pytest.mark.slow
def test_streaming_parser_agrees_with_json_loads_on_cut_and_mutated_documents():
    text = (DATA / "reach_azure.json").read_text()
    rng = make_rng(11)
    cuts = sorted(set(rng.integers(0, len(text), 150).tolist()) | {0, 1, 2, len(text) - 1, len(text)})
    cases = [text[:cut] for cut in cuts]
    for position in rng.integers(0, len(text), 150):
        cases.append(text[:position] + str(rng.choice(list(',:[]{}" 0x'))) + text[position + 1:])
    cases += ['{"frames": [1, 2], "frames": [3]}', '{"frames": [1], "frames": 5}', "{}", "[]", " 7 ",
              '{"a": 1,}', '{"frames": [1,]}', '{"frames" 1}', '{"frames": []} x']
    for case in cases:
        assert _outcome(_streamed, case) == _outcome(json.loads, case), case[:80]


def test_azure_reader_follows_the_files_joint_names_wherever_they_stand(tmp_path):
    document = json.loads((DATA / "reach_azure.json").read_text())
    names = document.pop("joint_names")
    reordered = names[::-1]
    for frame in document["frames"]:
        for body in frame["bodies"]:
            body["joint_positions"] = body["joint_positions"][::-1]
    frames = document.pop("frames")
    path = tmp_path / "frames_first.json"
    path.write_text(json.dumps({"frames": frames, "joint_names": reordered, **document}))
    expected = recording.read_azure_json(DATA / "reach_azure.json")
    got = recording.read_azure_json(path)
    assert np.allclose(got[["t", "x", "y", "z"]], expected[["t", "x", "y", "z"]], equal_nan=True)
    assert got["tracked"].equals(expected["tracked"])
    hidden = tmp_path / "names_in_a_string.json"          # the guess finds a decoy; the parsed names win
    hidden.write_text(json.dumps({"note": '"joint_names": ["WRIST_RIGHT"]', "frames": frames,
                                  "joint_names": reordered}))
    assert np.allclose(recording.read_azure_json(hidden)[["x", "y", "z"]], expected[["x", "y", "z"]],
                       equal_nan=True)


@pytest.mark.parametrize("name", ["reach_xyz.csv", "reach_kinect_v2.csv", "reach_azure.json"])
def test_a_byte_order_mark_and_windows_line_ends_change_nothing(name, tmp_path):
    text = (DATA / name).read_text()
    path = tmp_path / name
    path.write_bytes(b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode())
    expected, got = recording.read_recording(DATA / name), recording.read_recording(path)
    assert np.array_equal(got[["t", "x", "y", "z"]].to_numpy(), expected[["t", "x", "y", "z"]].to_numpy(),
                          equal_nan=True)
    assert got["tracked"].equals(expected["tracked"])
