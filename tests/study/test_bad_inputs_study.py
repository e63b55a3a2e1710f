"""Bad-input catalogue of the study stage: the study folder, study.toml, the judgments, the output folder.

Each case builds a small study folder under ``tmp_path`` (three data/raw reaches and one judge),
spoils one thing, and asserts the error class, that the message names the offending file, key
or value, and that nothing on disk changed; each runs under the per-case time limit.
"""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import pytest

from cpnet_lab import paths
from cpnet_lab.errors import CpnetLabError, DataFileError, InputError, RecordingError
from cpnet_lab.study import MANIFEST, run_study

JUDGMENTS = "better,worse,note\nT4,T1,a\nT1,T3,b\nT4,T3,c\n"


def _study(root: Path, reaches=("T1", "T3", "T4"), judgments=JUDGMENTS) -> Path:
    folder = root / "study"
    (folder / "recordings").mkdir(parents=True)
    (folder / "judgments").mkdir()
    for name in reaches:
        shutil.copy(paths.raw_dir() / f"learn10_{name}.json", folder / "recordings" / f"{name}.json")
    (folder / "judgments" / "ann.csv").write_text(judgments)
    return folder


def _digest(root: Path) -> dict:
    return {p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(root.rglob("*")) if p.is_file()}


def _with(change, **run_options):
    """A case: the standard study with ``change(folder)`` applied, then run_study(folder, **run_options)."""
    def case(root: Path):
        folder = _study(root)
        change(folder)
        return lambda: run_study(folder, progress=False, figures=False, **run_options)
    return case


def _toml(text):
    return _with(lambda f: (f / "study.toml").write_text(text))


def _judgments(text):
    return _with(lambda f: (f / "judgments" / "ann.csv").write_text(text))


def _touch(relative, text="x"):
    def change(folder):
        path = folder / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return change


def _own_file_changed(folder):
    out = folder / "results"
    out.mkdir()
    (out / "optimum.txt").write_text("000001111 edited by hand\n")
    (out / MANIFEST).write_text(f"{hashlib.sha256(b'000001111').hexdigest()}  optimum.txt\n")


def _remove(relative):
    def change(folder):
        target = folder / relative
        shutil.rmtree(target) if target.is_dir() else target.unlink()
    return change


def _raw(call):
    def case(root: Path):
        folder = _study(root)
        return lambda: call(folder)
    return case


def _out_is_a_file(root: Path):
    folder = _study(root)
    (root / "elsewhere.txt").write_text("mine")
    return lambda: run_study(folder, out=root / "elsewhere.txt", progress=False)


CASES = [
    # --- the folder ---------------------------------------------------------------------------------
    ("folder-missing", _raw(lambda f: run_study(f / "nope", progress=False)), InputError, r"nope: study folder not found"),
    ("folder-not-a-path", _raw(lambda f: run_study(42, progress=False)), InputError, r"folder must be a path .* 42"),
    ("progress-not-bool", _raw(lambda f: run_study(f, progress="yes")), InputError, r"progress must be True or False"),
    ("no-recordings-folder", _with(_remove("recordings")), InputError, r"recordings: no recordings folder"),
    ("one-recording", _with(lambda f: [(f / "recordings" / n).unlink() for n in ("T3.json", "T4.json")]),
     InputError, r"recordings: 1 recording \(T1\.json\); a study needs at least two"),
    ("same-stem-two-formats", _with(_touch("recordings/T1.csv", "t,x,y,z\n")), InputError,
     r"T1\.(csv|json): a second recording named 'T1' \(also T1\.(json|csv)\)"),
    ("unsupported-format", _with(_touch("recordings/T5.mp4")), InputError, r"T5\.mp4: unsupported recording format '\.mp4'"),
    ("broken-recording", _with(_touch("recordings/T1.json", '{"frames": [')), RecordingError, r"T1\.json"),
    # --- study.toml -----------------------------------------------------------------------------------
    ("toml-unknown-key", _toml('colour = "red"\n'), InputError,
     r"study\.toml: unknown key\(s\) \['colour'\]; allowed: marker, up, forward, alpha1, alpha2, preprocessing"),
    ("toml-not-toml", _toml("alpha1 = = 3\n"), InputError, r"study\.toml: not a TOML file"),
    ("toml-axis-word", _toml('up = "vertical"\n'), InputError, r"study\.toml: up='vertical' is not a signed lab axis"),
    ("toml-axis-number", _toml('forward = 3\n'), InputError, r"study\.toml: forward=3 is not a signed lab axis"),
    ("toml-axis-same", _toml('up = "+x"\nforward = "-x"\n'), InputError,
     r"study\.toml: up='\+x' and forward='-x' name the same lab axis"),
    ("toml-alpha-range", _toml("alpha1 = 1.5\n"), InputError, r"study\.toml: alpha1 must be a number in \[0, 1\], got 1\.5"),
    ("toml-alpha-string", _toml('alpha2 = "0.7"\n'), InputError, r"study\.toml: alpha2 must be a number in \[0, 1\], got '0\.7'"),
    ("toml-marker-empty", _toml('marker = ""\n'), InputError, r"study\.toml: marker must be a marker name"),
    ("toml-preprocessing-unknown", _toml("[preprocessing]\nsmoothing = 3\n"), InputError,
     r"study\.toml: unknown \[preprocessing\] key\(s\) \['smoothing'\]; allowed: filter, radius"),
    ("toml-preprocessing-marker", _toml('[preprocessing]\nmarker = "RWRA"\n'), InputError,
     r"\['marker'\] \(marker, up and forward are top-level keys\)"),
    ("toml-preprocessing-not-table", _toml('preprocessing = "mean"\n'), InputError, r"preprocessing must be a table"),
    ("toml-preprocessing-bad-filter", _toml('[preprocessing]\nfilter = "gauss"\n'), InputError,
     r"T1\.json: unknown filter 'gauss'"),
    ("marker-not-in-file", _with(lambda f: [(f / "study.toml").write_text('marker = "RWRA"\nforward = "-x"\n'),
                                            shutil.copyfile(paths.real_dir() / "pyomeca" / "markers.csv",
                                                            f / "recordings" / "trial.csv")]),
     InputError, r"trial\.csv: no marker 'RWRA' in the file; labels in the file: .*Daphnee:WRIST"),
    # --- options ------------------------------------------------------------------------------------
    ("alpha1-argument", _with(lambda f: None, alpha1=1.5), InputError, r"alpha1 must be a number in \[0, 1\], got 1\.5"),
    ("alpha2-argument-string", _with(lambda f: None, alpha2="0.7"), InputError, r"alpha2 must be a number .* '0\.7'"),
    ("judge-unknown", _with(lambda f: None, judge="bob"), InputError, r"judge 'bob' has no judgments file .* \['ann'\]"),
    # --- judgments ----------------------------------------------------------------------------------
    ("no-judgments-folder", _with(_remove("judgments")), InputError, r"judgments: no judgments folder"),
    ("no-judgments-file", _with(_remove("judgments/ann.csv")), InputError, r"judgments: no judgments \(\*\.csv"),
    ("judgment-unknown-reach", _judgments("better,worse\nT4,T7\nT1,T3\n"), DataFileError,
     r"ann\.csv: row 1 worse 'T7' is not one of the trajectories \['T1', 'T3', 'T4'\]"),
    ("judgment-self", _judgments("better,worse\nT4,T1\nT3,T3\n"), DataFileError, r"ann\.csv: row 2 compares 'T3' with itself"),
    ("judgment-no-header", _judgments("T4,T1\nT1,T3\n"), DataFileError, r"ann\.csv: expected a header with columns better,worse"),
    ("judgment-one-comparison", _judgments("better,worse\nT4,T1\n"), InputError,
     r"the judgments give 1 comparison of different codes"),
    # --- the output folder --------------------------------------------------------------------------
    ("out-foreign-file", _with(_touch("results/thesis.docx")), InputError,
     r"results: the output folder holds files the study command did not write \(thesis\.docx\)"),
    ("out-own-file-changed", _with(_own_file_changed), InputError, r"results: optimum\.txt changed since the study command wrote it"),
    ("out-damaged-manifest", _with(_touch(f"results/{MANIFEST}", "garbage\n")), InputError, r"MANIFEST\.sha256: line 1"),
    ("out-in-recordings", _raw(lambda f: run_study(f, out=f / "recordings" / "res", progress=False)), InputError,
     r"the output folder may not be inside or hold .*recordings"),
    ("out-holds-the-study", _raw(lambda f: run_study(f, out=f, progress=False)), InputError,
     r"may not be inside or hold"),
    ("out-is-a-file", _out_is_a_file, InputError, r"elsewhere\.txt: exists and is not a folder"),
    ("out-not-a-path", _raw(lambda f: run_study(f, out=3, progress=False)), InputError, r"out must be a path"),
]


@pytest.mark.parametrize("make, error, message", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_raises_a_named_error_and_changes_nothing(make, error, message, tmp_path, time_limit):
    call = make(tmp_path)
    before = _digest(tmp_path)
    with pytest.raises(error, match=message) as caught:
        call()
    assert isinstance(caught.value, CpnetLabError)
    assert _digest(tmp_path) == before
    assert not [p for p in tmp_path.rglob(".*") if p.name.startswith(".results")]


def test_the_catalogue_is_large_and_its_ids_unique():
    ids = [case[0] for case in CASES]
    assert len(ids) >= 25 and len(set(ids)) == len(ids)
