"""The one-call §2.3 chain of cpnet_lab.recordings.preprocessing: shapes, options, intermediates, bad input."""

import hashlib
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from cpnet_lab.recordings import encoding
from cpnet_lab.recordings import preprocessing
from cpnet_lab.recordings import readers as recording
from cpnet_lab.errors import RecordingError

DATA = Path(__file__).resolve().parents[1] / "data" / "recordings"
REST = np.array([-0.2, -0.1, 2.5])      # fixture wrist at rest, paper's Kinect frame (m)
MOVE = np.array([0.0, 0.3, -0.3])       # fixture reach, up and towards the camera (m)


def _digest(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@pytest.mark.parametrize("name", ["reach_azure.json", "reach_kinect_v2.csv", "reach_xyz.csv"])
def test_load_trajectory_gives_the_interface_shape(name):
    before = _digest(DATA / name)
    trajectory = preprocessing.load_trajectory(DATA / name)
    assert trajectory.shape == (11, 3)
    assert np.array_equal(trajectory[0], np.zeros(3))
    assert trajectory[-1] == pytest.approx(MOVE, abs=0.02)
    # a straight minimum-jerk reach, time-uniform: slow start, fast finish
    assert encoding.pattern_to_string(encoding.encode(trajectory))[:3] == "000"
    assert encoding.pattern_to_string(encoding.encode(trajectory))[-3:] == "111"
    assert _digest(DATA / name) == before                   # never modified


def test_process_recording_keeps_intermediates_and_options():
    reach = preprocessing.process_recording(DATA / "reach_azure.json", filter="median", radius=2,
                                        resampling_method="arc_length")
    assert reach.skipped_frames == 2 and reach.options["filter"] == "median"
    assert reach.filtered.shape == (73, 3) and reach.reach_times.shape[0] == reach.reach_filtered.shape[0]
    steps = np.linalg.norm(np.diff(reach.trajectory[1:], axis=0), axis=1)
    assert np.ptp(steps) < 0.01                             # arc-length spacing
    given = preprocessing.process_recording(DATA / "reach_azure.json", d0=REST)
    assert given.d0 == pytest.approx(REST)


BAD = [
    ("empty.json", {}, "empty"),
    ("empty.csv", {}, "empty"),
    ("truncated_azure.json", {}, "not valid JSON"),
    ("no_tracked_azure.json", {}, "no tracked frames"),
    ("few_tracked_azure.json", {}, "only 8 tracked frames"),
    ("nonmonotonic_azure.json", {}, "non-monotonic"),
    ("duplicate_timestamps_xyz.csv", {}, "duplicated timestamps"),
    ("nan_xyz.csv", {}, "NaN or inf"),
    ("inf_xyz.csv", {}, "NaN or inf"),
    ("millimetres_xyz.csv", {}, "millimetres read as metres"),
    ("reach_xyz.csv", {"reader_options": {"units": "mm"}}, "metres read as millimetres"),
    ("no_wrist_kinect_v2.csv", {}, "no rows for joint"),
    ("reach_azure.json", {"reader_options": {"joint": "WRIST_MIDDLE"}}, "unknown joint"),
    ("reach_kinect_v2.csv", {"reader_options": {"joint": "Wrist"}}, "unknown Kinect v2 joint"),
    ("out_and_back_xyz.csv", {}, "target equals the origin"),
    ("missing.json", {}, "no such recording"),
]


@pytest.mark.parametrize("name, options, message", BAD)
def test_bad_input_names_the_file_and_the_fault(name, options, message, tmp_path):
    source = DATA / name
    if source.exists():
        shutil.copy(source, tmp_path / name)
        before = _digest(tmp_path / name)
    with pytest.raises(RecordingError, match=message) as info:
        preprocessing.load_trajectory(tmp_path / name, **options)
    assert name in str(info.value)
    if source.exists():
        assert _digest(tmp_path / name) == before


def test_long_gap_inside_the_reach_is_refused(tmp_path):
    document = json.loads((DATA / "reach_azure.json").read_text())
    for k in range(30, 42):                                # 0.4 s without the skeleton, mid-reach
        document["frames"][k]["bodies"] = []
    path = tmp_path / "gap.json"
    path.write_text(json.dumps(document))
    with pytest.raises(RecordingError, match="untracked for 0.4"):
        preprocessing.load_trajectory(path)
    assert preprocessing.load_trajectory(path, max_gap_s=None).shape == (11, 3)


def test_no_rest_before_the_reach_needs_d0():
    frame = recording.read_xyz_csv(DATA / "reach_xyz.csv").iloc[30:].reset_index(drop=True)
    frame.attrs["source"] = "cropped"
    with pytest.raises(RecordingError, match="cannot measure D0"):
        preprocessing.process_frame(frame)
    assert preprocessing.process_frame(frame, d0=REST).trajectory.shape == (11, 3)


def test_process_frame_leaves_its_input_alone():
    frame = recording.read_xyz_csv(DATA / "reach_xyz.csv")
    before = frame.copy()
    reach = preprocessing.process_frame(frame)
    assert frame.equals(before) and reach.recording is frame
    assert reach.frames.attrs["source"].endswith("reach_xyz.csv")


def test_chain_agrees_with_its_steps():
    frame = recording.read_xyz_csv(DATA / "reach_xyz.csv")
    reach = preprocessing.process_frame(frame, filter="none")
    tracked = recording.drop_untracked(frame)
    segment = recording.segment_reach(tracked)
    assert reach.segment == segment
    d0 = recording.rest_pose(tracked, segment)
    assert reach.d0 == pytest.approx(d0)
    relative = tracked[["x", "y", "z"]].to_numpy() - d0
    assert reach.trajectory[-1] == pytest.approx(relative[segment.end])
    assert reach.trajectory[5] == pytest.approx(
        [np.interp(0.5 * (segment.start_time + segment.end_time), tracked["t"], relative[:, k])
         for k in range(3)])


@pytest.mark.parametrize("options, unknown", [
    (dict(resampling="x"), r"\['resampling'\] \('resampling' is spelled resampling_method\)"),
    (dict(foo=1), r"\['foo'\]"),
])
def test_unknown_chain_options_are_refused_with_the_allowed_keywords(options, unknown):
    from cpnet_lab.errors import InputError

    path = DATA / "reach_azure.json"
    with pytest.raises(InputError, match=unknown + r".*allowed: format, reader_options, filter, radius, "
                                         r"resampling_method"):
        preprocessing.load_trajectory(path, **options)
    with pytest.raises(InputError, match=unknown):
        preprocessing.process_recording(path, **options)


def test_public_functions_of_the_recording_modules_document_parameters_and_returns():
    """numpy-style docstrings: a Parameters section if it takes arguments, a Returns section if a function."""
    import inspect

    from cpnet_lab.synthetic import simulate

    missing = []
    for module in (recording, preprocessing, simulate, encoding):
        for name in module.__all__:
            obj = getattr(module, name)
            members = [(name, obj)]
            if inspect.isclass(obj):
                members += [(f"{name}.{k}", v) for k, v in vars(obj).items()
                            if not k.startswith("_") and inspect.isfunction(v)]
            for label, member in members:
                if not inspect.isfunction(member):
                    continue
                doc = inspect.getdoc(member) or ""
                arguments = [p for p in inspect.signature(member).parameters if p != "self"]
                if arguments and "Parameters\n----------" not in doc:
                    missing.append(f"{module.__name__}.{label}: Parameters")
                if "Returns\n-------" not in doc:
                    missing.append(f"{module.__name__}.{label}: Returns")
    assert not missing, missing


def test_choice_table_encodes_every_recording_under_every_choice():
    from cpnet_lab.errors import EncodingError, InputError

    files = {"A": DATA / "reach_azure.json", "B": DATA / "reach_xyz.csv"}
    loaded = preprocessing.trajectories_by_choice(files, filters=("mean", "none"), methods=("time", "arc_length"),
                                                  radius=2)
    assert list(loaded)[:3] == [("mean", "time", "A"), ("mean", "time", "B"), ("mean", "arc_length", "A")]
    assert len(loaded) == 8
    expected = preprocessing.load_trajectory(files["B"], filter="none", radius=2, resampling_method="arc_length")
    assert loaded[("none", "arc_length", "B")] == pytest.approx(expected)
    table = encoding.choice_table(loaded)
    assert list(table.columns) == ["filter", "resampling", "A", "B"]
    assert table[["filter", "resampling"]].values.tolist() == [["mean", "time"], ["mean", "arc_length"],
                                                               ["none", "time"], ["none", "arc_length"]]
    for _, row in table.iterrows():
        for name in "AB":
            bits = encoding.encode(loaded[(row["filter"], row["resampling"], name)])
            assert row[name] == encoding.pattern_to_string(bits)
    with pytest.raises(EncodingError, match=r"missing \{\('mean', 'time'\): \['B'\]\}"):
        encoding.choice_table({k: v for k, v in loaded.items() if k != ("mean", "time", "B")})
    with pytest.raises(EncodingError, match="triples"):
        encoding.choice_table({("mean", "A"): loaded[("mean", "time", "A")]})
    with pytest.raises(InputError, match="choices being varied"):
        preprocessing.trajectories_by_choice(files, filter="mean")
    with pytest.raises(InputError, match=r"\['resampling'\]"):
        preprocessing.trajectories_by_choice(files, resampling="time")
    with pytest.raises(InputError, match="at least one"):
        preprocessing.trajectories_by_choice(files, filters=())


def test_table1_codes_joins_the_bits_of_both_tables():
    from cpnet_lab.errors import EncodingError

    table = encoding.track_data_table(encoding.PAPER_PATTERNS, encoding.PAPER_RANKING)
    codes = encoding.table1_codes(table)
    assert list(codes.columns) == ["outcome", "tag", "ours", "printed"]
    assert codes["printed"].tolist() == [code for _, _, code in encoding.PAPER_TABLE1]
    assert codes["ours"].tolist() == [encoding.PAPER_PATTERNS[n] for n in table["trajectory"]]
    assert codes["ours"].tolist() == [encoding.pattern_to_string(r) for r in table[[f"P{i}" for i in range(1, 10)]].to_numpy()]
    assert (encoding.table1_codes(table, printed=table)["printed"] == codes["ours"]).all()
    with pytest.raises(EncodingError, match="rows"):
        encoding.table1_codes(table, printed=table.iloc[:3])
    with pytest.raises(EncodingError, match=r"lacks column\(s\) \['P9'\]"):
        encoding.table1_codes(table.drop(columns="P9"))


def test_chain_defaults_are_the_steps_defaults():
    """process_frame repeats the steps' defaults in its signature; they (and the errata quoting them) agree."""
    import inspect

    from cpnet_lab.recordings import filtering, segmentation

    chain = inspect.signature(preprocessing.process_frame).parameters
    steps = {**inspect.signature(segmentation.segment_reach).parameters,
             **inspect.signature(segmentation.check_gaps).parameters,
             **inspect.signature(segmentation.rest_pose).parameters,
             "radius": inspect.signature(filtering.apply_filter).parameters["radius"]}
    shared = [name for name in chain if name in steps and name not in ("frames", "segment")]
    assert len(shared) >= 7
    for name in shared:
        assert chain[name].default == steps[name].default, name
