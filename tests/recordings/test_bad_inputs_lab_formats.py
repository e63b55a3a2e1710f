"""Bad-input catalogue of the motion-capture readers (C3D, TRC, Vicon CSV), their writers and lab options.

Each case builds its input (files under ``tmp_path``, from the vendored real trial or a synthetic reach),
asserts the error class and that the message names the offending file, option or value, and runs under
the per-case time limit of the root conftest.py.
"""

from pathlib import Path

import numpy as np
import pytest

from cpnet_lab import load_trajectory, paths, recordings
from cpnet_lab.errors import CpnetLabError, InputError, RecordingError

TRIAL = paths.real_dir() / "pyomeca"
C3D = TRIAL / "markers_analogs.c3d"
VICON = TRIAL / "markers.csv"
XYZ = paths.project_root() / "tests/data/recordings/reach_xyz.csv"


def _reach(n=240, rate_hz=120.0):
    """Lab-frame wrist of a minimum-jerk reach with rest before and after (Z up, forward +x), metres."""
    t = np.arange(n) / rate_hz
    s = np.clip((t - 0.5) / 1.0, 0, 1)
    return np.array([0.35, -0.2, 0.85]) + np.outer(10 * s**3 - 15 * s**4 + 6 * s**5, [0.4, 0.0, 0.2])


def _c3d(folder: Path, name: str, markers: dict, rate_hz=120) -> Path:
    return recordings.write_c3d(folder / name, markers, rate_hz=rate_hz)


def _trc_lines(folder: Path, name: str, change, markers=None) -> Path:
    """A TRC of the synthetic reach with ``change(lines)`` applied (lines without their newlines)."""
    path = recordings.write_trc(folder / "source.trc", markers or {"S:WRIST": _reach()}, rate_hz=120)
    lines = path.read_text().splitlines()
    out = folder / name
    out.write_text("\n".join(change(lines)) + "\n")
    return out


def _trc_text(folder: Path, name: str, change) -> Path:
    path = recordings.write_trc(folder / "source.trc", {"S:WRIST": _reach()}, rate_hz=120)
    out = folder / name
    out.write_text(change(path.read_text()))
    return out


def _set(lines, row, column, value):
    cells = lines[row].split("\t")
    cells[column] = value
    lines[row] = "\t".join(cells)
    return lines


def _vicon(folder: Path, name: str, change) -> Path:
    """The real Vicon CSV with ``change(lines)`` applied (CRLF kept)."""
    lines = VICON.read_bytes().decode().split("\r\n")
    out = folder / name
    out.write_bytes("\r\n".join(change(lines)).encode())
    return out


def _vicon_cell(row, label, offset, value):
    def change(lines):
        column = lines[2].split(",").index(label) + offset
        cells = lines[row].split(",")
        cells[column] = value
        lines[row] = ",".join(cells)
        return lines
    return change


def _bytes(folder: Path, name: str, content: bytes) -> Path:
    path = folder / name
    path.write_bytes(content)
    return path


CASES = [
    # --- C3D ---------------------------------------------------------------------------------------
    ("c3d-truncated-data", lambda d, env: recordings.read_recording(_bytes(d, "cut.c3d", C3D.read_bytes()[:1_125_000])),
     RecordingError, r"cut\.c3d: truncated: the header states 580 frames, the file holds 288 complete ones"),
    ("c3d-truncated-last-frame", lambda d, env: recordings.read_c3d(_bytes(d, "cut.c3d", C3D.read_bytes()[:-1000])),
     RecordingError, r"cut\.c3d: truncated: the header states 580 frames, the file holds 579"),
    ("c3d-truncated-parameters", lambda d, env: recordings.read_recording(_bytes(d, "cut.c3d", C3D.read_bytes()[:3000])),
     RecordingError, r"cut\.c3d: not a readable C3D file, truncated or corrupt"),
    ("c3d-empty", lambda d, env: recordings.read_recording(_bytes(d, "empty.c3d", b"")),
     RecordingError, r"empty\.c3d: not a C3D file"),
    ("c3d-text", lambda d, env: recordings.read_recording(_bytes(d, "notes.c3d", b"t,x,y,z\n0,1,2,3\n")),
     RecordingError, r"notes\.c3d: not a C3D file \(byte 2 is not the C3D parameter key 0x50\)"),
    ("c3d-missing", lambda d, env: recordings.read_recording(d / "nowhere.c3d"),
     RecordingError, r"nowhere\.c3d: no such recording file"),
    ("c3d-directory", lambda d, env: recordings.read_c3d(d),
     RecordingError, r"is a directory"),
    ("c3d-marker-not-in-file", lambda d, env: recordings.read_recording(C3D, marker="NOSE"),
     InputError, r"markers_analogs\.c3d: no marker 'NOSE' in the file; labels in the file: \[.*'Daphnee:WRIST'"),
    ("c3d-marker-not-a-string", lambda d, env: recordings.read_recording(C3D, marker=7),
     InputError, r"markers_analogs\.c3d: marker must be a marker label \(str\), got 7"),
    ("c3d-no-wrist-label", lambda d, env: recordings.read_recording(
        _c3d(d, "nowrist.c3d", {"S:ELBOW": _reach(), "S:INDEX": _reach()})),
     InputError, r"nowrist\.c3d: no marker ends in 'WRIST'; pass marker= .*\['S:ELBOW', 'S:INDEX'\]"),
    ("c3d-two-wrists", lambda d, env: recordings.read_recording(
        _c3d(d, "two.c3d", {"S:LWRIST": _reach(), "S:RWRIST": _reach()})),
     InputError, r"two\.c3d: 2 markers end in 'WRIST' \(\['S:LWRIST', 'S:RWRIST'\]\)"),
    ("c3d-ambiguous-marker", lambda d, env: recordings.read_recording(
        _c3d(d, "twosubjects.c3d", {"A:WRIST": _reach(), "B:WRIST": _reach()}), marker="WRIST"),
     InputError, r"twosubjects\.c3d: marker='WRIST' matches \['A:WRIST', 'B:WRIST'\]"),
    ("c3d-units-disagree", lambda d, env: recordings.read_recording(C3D, units="m"),
     InputError, r"markers_analogs\.c3d: units='m' disagrees with the header's unit 'mm'"),
    ("c3d-units-unknown", lambda d, env: recordings.read_recording(C3D, units="inch"),
     InputError, r"markers_analogs\.c3d: unknown length unit units='inch'"),
    ("c3d-never-tracked", lambda d, env: load_trajectory(
        _c3d(d, "unseen.c3d", {"S:WRIST": np.full((100, 3), np.nan), "S:ELBOW": _reach(100)})),
     RecordingError, r"unseen\.c3d: no tracked frames \(100 frames"),
    # --- the reach inside a lab trial --------------------------------------------------------------
    ("no-reach-still-wrist", lambda d, env: load_trajectory(
        _c3d(d, "still.c3d", {"S:WRIST": np.tile([0.3, -0.2, 0.9], (240, 1))})),
     RecordingError, r"still\.c3d: no reach found .*\(peak 0\.000 m/s\).*hardly moves"),
    ("no-reach-never-comes-to-rest", lambda d, env: load_trajectory(
        _c3d(d, "cut_mid_reach.c3d", {"S:WRIST": _reach(120)})),
     RecordingError, r"cut_mid_reach\.c3d: the wrist never comes to rest: the first movement starts at "
                     r"t = 0\.5\d+ s and is still above 0\.050 m/s in the last frame"),
    ("no-rest-before-the-reach", lambda d, env: load_trajectory(
        _c3d(d, "late_start.c3d", {"S:WRIST": _reach()[80:]})),
     RecordingError, r"late_start\.c3d: the wrist is already moving in the first frame"),
    ("reach-rule-unknown", lambda d, env: load_trajectory(C3D, forward="-x", reach="all"),
     InputError, r"markers_analogs\.c3d: unknown reach rule reach='all'; choose one of \('auto', 'span', 'first'\)"),
    # --- lab axes ----------------------------------------------------------------------------------
    ("axes-unknown-up", lambda d, env: recordings.read_recording(C3D, up="+q"),
     InputError, r"up='\+q' is not a signed lab axis; use one of '\+x', '-x'"),
    ("axes-up-is-a-word", lambda d, env: load_trajectory(C3D, up="vertical"),
     InputError, r"up='vertical' is not a signed lab axis"),
    ("axes-forward-not-a-string", lambda d, env: recordings.read_recording(VICON, forward=1),
     InputError, r"forward=1 is not a signed lab axis"),
    ("axes-same-axis", lambda d, env: recordings.read_recording(C3D, up="+z", forward="-z"),
     InputError, r"up='\+z' and forward='-z' name the same lab axis"),
    ("axes-same-axis-trc", lambda d, env: recordings.read_trc(XYZ, up="y", forward="+y"),
     InputError, r"up='y' and forward='\+y' name the same lab axis"),
    ("kinect-with-up", lambda d, env: load_trajectory(XYZ, up="+z"),
     InputError, r"reach_xyz\.csv: up='\+z' apply to motion-capture files \('c3d', 'trc', 'vicon_csv'\) only"),
    ("kinect-with-marker", lambda d, env: recordings.read_recording(XYZ, marker="WRIST", forward="-x"),
     InputError, r"reach_xyz\.csv: marker='WRIST', forward='-x' apply to motion-capture files"),
    ("marker-given-twice", lambda d, env: load_trajectory(C3D, marker="WRIST", reader_options={"marker": "WRIST"}),
     InputError, r"markers_analogs\.c3d: marker given twice, as marker= and in reader_options"),
    ("unknown-lab-option", lambda d, env: recordings.read_recording(C3D, joint="WristRight"),
     InputError, r"markers_analogs\.c3d: unknown option\(s\) \['joint'\] for the 'c3d' reader"),
    # --- TRC ---------------------------------------------------------------------------------------
    ("trc-numframes-more-than-rows", lambda d, env: recordings.read_recording(
        _trc_lines(d, "short.trc", lambda lines: _set(lines, 2, 2, "300"))),
     RecordingError, r"short\.trc: the header states NumFrames = 300 but the file holds 240 data rows \(truncated\?\)"),
    ("trc-numframes-fewer-than-rows", lambda d, env: recordings.read_recording(
        _trc_lines(d, "long.trc", lambda lines: _set(lines, 2, 2, "200"))),
     RecordingError, r"long\.trc: the header states NumFrames = 200 but the file holds 240 data rows$"),
    ("trc-rows-cut", lambda d, env: recordings.read_recording(
        _trc_lines(d, "cut.trc", lambda lines: lines[:100])),
     RecordingError, r"cut\.trc: the header states NumFrames = 240 but the file holds 94 data rows"),
    ("trc-last-row-cut", lambda d, env: recordings.read_recording(
        _trc_text(d, "cutrow.trc", lambda text: text.rstrip("\n")[:-12])),
     RecordingError, r"cutrow\.trc: truncated: the last row \(line 246\) stops after 4 of 5 cells"),
    ("trc-nummarkers-disagrees", lambda d, env: recordings.read_recording(
        _trc_lines(d, "markers.trc", lambda lines: _set(lines, 2, 3, "2"))),
     RecordingError, r"markers\.trc: the header states NumMarkers = 2 but line 4 names 1 markers"),
    ("trc-numframes-not-a-count", lambda d, env: recordings.read_recording(
        _trc_lines(d, "count.trc", lambda lines: _set(lines, 2, 2, "2.5"))),
     RecordingError, r"count\.trc: TRC header NumFrames = '2\.5' is not a count"),
    ("trc-header-key-missing", lambda d, env: recordings.read_recording(
        _trc_lines(d, "keys.trc", lambda lines: _set(lines, 1, 4, "Unit"))),
     RecordingError, r"keys\.trc: TRC header line 2 lacks \['Units'\]"),
    ("trc-units-not-length", lambda d, env: recordings.read_recording(
        _trc_lines(d, "inches.trc", lambda lines: _set(lines, 2, 4, "in"))),
     RecordingError, r"inches\.trc: the header's unit 'in' is not a length unit"),
    ("trc-units-blank", lambda d, env: recordings.read_recording(
        _trc_lines(d, "nounits.trc", lambda lines: _set(lines, 2, 4, ""))),
     RecordingError, r"nounits\.trc: the header states no length unit; pass units="),
    ("trc-not-a-number", lambda d, env: recordings.read_recording(
        _trc_lines(d, "word.trc", lambda lines: _set(lines, 10, 3, "abc"))),
     RecordingError, r"word\.trc: line 11: S:WRIST Y = 'abc' is not a number"),
    ("trc-infinite", lambda d, env: recordings.read_recording(
        _trc_lines(d, "inf.trc", lambda lines: _set(lines, 10, 2, "inf"))),
     RecordingError, r"inf\.trc: line 11: S:WRIST X = 'inf' is not finite"),
    ("trc-partial-frame", lambda d, env: recordings.read_recording(
        _trc_lines(d, "partial.trc", lambda lines: _set(lines, 10, 3, ""))),
     RecordingError, r"partial\.trc: line 11: marker 'S:WRIST' has some of X, Y, Z empty"),
    ("trc-blank-time", lambda d, env: recordings.read_recording(
        _trc_lines(d, "notime.trc", lambda lines: _set(lines, 10, 1, ""))),
     RecordingError, r"notime\.trc: line 11: the Time cell is empty"),
    ("trc-time-backwards", lambda d, env: recordings.read_recording(
        _trc_lines(d, "back.trc", lambda lines: _set(lines, 10, 1, "0.001"))),
     RecordingError, r"back\.trc: non-monotonic \(decreasing\) timestamps"),
    ("trc-extra-cells", lambda d, env: recordings.read_recording(
        _trc_lines(d, "wide.trc", lambda lines: _set(lines, 10, 4, "1\t2"))),
     RecordingError, r"wide\.trc: line 11 has 6 cells, more than the 5 the header implies"),
    ("trc-header-only", lambda d, env: recordings.read_recording(
        _trc_lines(d, "head.trc", lambda lines: lines[:3])),
     RecordingError, r"head\.trc: truncated: a TRC file has 5 header lines, this one has 3"),
    ("trc-not-trc", lambda d, env: recordings.read_trc(XYZ),
     RecordingError, r"reach_xyz\.csv: not a TRC file"),
    ("trc-marker-not-in-file", lambda d, env: load_trajectory(
        _trc_lines(d, "one.trc", lambda lines: lines), marker="ELBOW"),
     InputError, r"one\.trc: no marker 'ELBOW' in the file; labels in the file: \['S:WRIST'\]"),
    # --- Vicon Nexus CSV ---------------------------------------------------------------------------
    ("vicon-truncated-last-row", lambda d, env: recordings.read_recording(
        _vicon(d, "cut.csv", lambda lines: lines[:-2] + [lines[-2][:40]])),
     RecordingError, r"cut\.csv: truncated: the last row \(line 585\) stops after 7 cells"),
    ("vicon-not-vicon", lambda d, env: recordings.read_vicon_csv(XYZ),
     RecordingError, r"reach_xyz\.csv: no 'Trajectories' section"),
    ("vicon-header-cut", lambda d, env: recordings.read_recording(_vicon(d, "head.csv", lambda lines: lines[:3])),
     RecordingError, r"head\.csv: truncated: the Trajectories section needs 4 header rows"),
    ("vicon-bad-rate", lambda d, env: recordings.read_recording(
        _vicon(d, "rate.csv", lambda lines: [lines[0], "fast"] + lines[2:])),
     RecordingError, r"rate\.csv: line 2: frame rate = 'fast' is not a number"),
    ("vicon-zero-rate", lambda d, env: recordings.read_recording(
        _vicon(d, "zero.csv", lambda lines: [lines[0], "0"] + lines[2:])),
     RecordingError, r"zero\.csv: line 2: the frame rate must be one positive number"),
    ("vicon-not-a-number", lambda d, env: recordings.read_recording(
        _vicon(d, "word.csv", _vicon_cell(20, "Daphnee:WRIST", 1, "n/a"))),
     RecordingError, r"word\.csv: line 21: Daphnee:WRIST Y = 'n/a' is not a number"),
    ("vicon-partial-frame", lambda d, env: recordings.read_recording(
        _vicon(d, "partial.csv", _vicon_cell(20, "Daphnee:WRIST", 2, ""))),
     RecordingError, r"partial\.csv: line 21: marker 'Daphnee:WRIST' has some of X, Y, Z empty"),
    ("vicon-mixed-units", lambda d, env: recordings.read_recording(
        _vicon(d, "units.csv", _vicon_cell(4, "Daphnee:WRIST", 2, "m"))),
     RecordingError, r"units\.csv: line 5: marker 'Daphnee:WRIST' has mixed units \['m', 'mm'\]"),
    ("vicon-bad-frame-number", lambda d, env: recordings.read_recording(
        _vicon(d, "frame.csv", lambda lines: lines[:20] + ["16.5" + lines[20][lines[20].index(","):]] + lines[21:])),
     RecordingError, r"frame\.csv: line 21: Frame = '16\.5' is not a frame number"),
    ("vicon-duplicated-frame", lambda d, env: recordings.read_recording(
        _vicon(d, "dup.csv", lambda lines: lines[:21] + [lines[20]] + lines[21:]), forward="-x"),
     RecordingError, r"dup\.csv: duplicated timestamps"),
    ("vicon-marker-not-in-file", lambda d, env: load_trajectory(VICON, marker="Daphnee:NOSE"),
     InputError, r"markers\.csv: no marker 'Daphnee:NOSE' in the file; labels in the file: \['boite:gauche_ext'"),
    ("vicon-no-frames", lambda d, env: recordings.read_recording(_vicon(d, "noframes.csv", lambda lines: lines[:5])),
     RecordingError, r"noframes\.csv: the recording has no frames"),
    # --- writers -----------------------------------------------------------------------------------
    ("write-c3d-exists", lambda d, env: recordings.write_c3d(_bytes(d, "old.c3d", b"x"), {"WRIST": _reach()}, 120),
     InputError, r"old\.c3d: exists; pass overwrite=True to replace it"),
    ("write-trc-exists", lambda d, env: recordings.write_trc(_bytes(d, "old.trc", b"x"), {"WRIST": _reach()}, 120),
     InputError, r"old\.trc: exists; pass overwrite=True"),
    ("write-c3d-suffix", lambda d, env: recordings.write_c3d(d / "reach.trc", {"WRIST": _reach()}, 120),
     InputError, r"reach\.trc: the file name must end in \.c3d"),
    ("write-shape", lambda d, env: recordings.write_trc(d / "flat.trc", {"WRIST": np.zeros((5, 2))}, 120),
     InputError, r"flat\.trc: marker 'WRIST': positions must have shape \(n, 3\), got \(5, 2\)"),
    ("write-lengths-differ", lambda d, env: recordings.write_c3d(d / "r.c3d", {"A": _reach(10), "B": _reach(12)}, 120),
     InputError, r"r\.c3d: every marker needs the same number of frames, got \[10, 12\]"),
    ("write-partial-nan", lambda d, env: recordings.write_c3d(d / "r.c3d", {"A": [[0.1, np.nan, 0.2]]}, 120),
     InputError, r"r\.c3d: marker 'A': a frame is either all NaN \(unseen\) or finite"),
    ("write-rate", lambda d, env: recordings.write_trc(d / "r.trc", {"A": _reach(10)}, 0),
     InputError, r"r\.trc: rate_hz must be a positive number of frames per second, got 0"),
    ("write-label-with-tab", lambda d, env: recordings.write_trc(d / "r.trc", {"A\tB": _reach(10)}, 120),
     InputError, r"r\.trc: marker labels must be non-blank strings without tabs"),
    ("write-no-markers", lambda d, env: recordings.write_c3d(d / "r.c3d", {}, 120),
     InputError, r"r\.c3d: markers must be a non-empty mapping"),
    ("write-units", lambda d, env: recordings.write_c3d(d / "r.c3d", {"A": _reach(10)}, 120, units="cm"),
     InputError, r"r\.c3d: units must be 'mm' or 'm', got 'cm'"),
    ("write-no-folder", lambda d, env: recordings.write_trc(d / "nowhere" / "r.trc", {"A": _reach(10)}, 120),
     InputError, r"r\.trc: the folder .*nowhere does not exist"),
]


@pytest.mark.parametrize("call, error, message", [pytest.param(*case[1:], id=case[0]) for case in CASES])
def test_bad_input_raises_a_named_cpnet_lab_error(call, error, message, tmp_path, monkeypatch, time_limit):
    with pytest.raises(error, match=message) as caught:
        call(tmp_path, monkeypatch)
    assert isinstance(caught.value, CpnetLabError)


def test_the_catalogue_is_large_and_its_ids_unique():
    ids = [case[0] for case in CASES]
    assert len(ids) >= 40 and len(set(ids)) == len(ids)


def test_a_refused_write_leaves_the_existing_file_alone(tmp_path):
    path = _bytes(tmp_path, "keep.c3d", b"precious")
    with pytest.raises(InputError):
        recordings.write_c3d(path, {"WRIST": _reach()}, 120)
    assert path.read_bytes() == b"precious"
    recordings.write_c3d(path, {"WRIST": _reach()}, 120, overwrite=True)
    assert len(recordings.read_c3d(path)) == 240
