"""The judging widget, driven headless (no browser): frames, buttons, keys, undo, the result."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest

from cpnet_lab import paths
from cpnet_lab.errors import DataFileError, InputError
from cpnet_lab.study import judging_plots
from cpnet_lab.study.judging import JudgmentsFile
from cpnet_lab.study.widgets import judging_widget

PNG = b"\x89PNG"


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("judging") / "study"
    (folder / "recordings").mkdir(parents=True)
    for k in range(1, 11):
        shutil.copy(paths.raw_dir() / f"learn10_T{k}.json", folder / "recordings" / f"T{k}.json")
    return folder


@pytest.fixture(scope="module")
def small(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("judging") / "small"
    (folder / "recordings").mkdir(parents=True)
    for k in (1, 2, 3):
        shutil.copy(paths.raw_dir() / f"learn10_T{k}.json", folder / "recordings" / f"T{k}.json")
    return folder


def test_frames_follow_the_reach_in_real_time():
    motion = judging_plots.reach_motion(paths.raw_dir() / "learn10_T4.json")
    limits = judging_plots.shared_limits([motion])
    frames = judging_plots.render_frames(motion, limits, fps=5)
    assert len(frames) == judging_plots.frame_count(motion, 5) == int(motion.duration * 5) + 1
    assert all(f.startswith(PNG) for f in frames) and len(set(frames)) == len(frames)
    assert limits.duration == motion.duration and limits.speed > motion.speed.max()
    with pytest.raises(InputError, match="fps"):
        judging_plots.render_frames(motion, limits, fps=0)
    with pytest.raises(InputError, match="ReachMotion"):
        judging_plots.shared_limits([])


def test_pair_on_screen_and_played_in_sync(small):
    widget = judging_widget(small, "anna", min_view_s=0, autoplay=False)
    trial = widget.judgments.next_trial
    frames = {n: widget._frames_of(n) for n in (trial.left, trial.right)}
    assert widget.play.max == max(len(f) for f in frames.values()) - 1
    assert widget.left_image.value == frames[trial.left][0] and widget.right_image.value == frames[trial.right][0]
    widget.play.value = widget.play.max
    assert widget.left_image.value == frames[trial.left][-1] and widget.right_image.value == frames[trial.right][-1]
    widget.replay()
    assert widget.play.value == 0 and widget.play.playing
    assert "0 / 3" in widget.progress.value and widget.undo_button.disabled


def test_buttons_keys_and_undo_write_the_file(small, tmp_path):
    folder = tmp_path / "s"
    shutil.copytree(small / "recordings", folder / "recordings")
    widget = judging_widget(folder, "anna", seed=4, min_view_s=0, autoplay=False)
    first = widget.judgments.next_trial
    widget.left_button.click()
    assert "1 / 3" in widget.progress.value
    second = widget.judgments.next_trial
    widget.keys.value = "j"                         # one key, the box emptied by the kernel
    assert widget.keys.value == "" and "2 / 3" in widget.progress.value
    widget.keys.value = "U"
    assert "1 / 3" in widget.progress.value and widget.judgments.next_trial == second
    widget.keys.value = "x"                          # not a key of the widget
    assert "1 / 3" in widget.progress.value
    widget.undo_button.click()
    assert widget.judgments.progress == (0, 3) and "Undone" in widget.message.value
    widget.keys.value = "f"
    with open(folder / "judgments" / "anna.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["left"], r["right"], r["chosen"]) for r in rows] == [(first.left, first.right, "left")]
    assert rows[0]["better"] == first.left and rows[0]["seed"] == "4"


def test_too_quick_an_answer_is_not_recorded(small, tmp_path):
    folder = tmp_path / "s"
    shutil.copytree(small / "recordings", folder / "recordings")
    widget = judging_widget(folder, "anna", min_view_s=60, autoplay=False)
    assert widget.choose("left") is None and "Too quick" in widget.message.value
    assert not (folder / "judgments" / "anna.csv").exists()


def test_bad_judgments_file_is_refused_by_name(small, tmp_path):
    folder = tmp_path / "s"
    shutil.copytree(small / "recordings", folder / "recordings")
    (folder / "judgments").mkdir()
    (folder / "judgments" / "anna.csv").write_text("better,worse,chosen,comment\nT1,T2,left,x\n")
    with pytest.raises(DataFileError, match=r"anna\.csv: columns better,worse,chosen,comment"):
        judging_widget(folder, "anna")
    with pytest.raises(InputError, match="min_view_s"):
        judging_widget(folder, "bert", min_view_s=-1)


def test_the_end_shows_run_study_of_the_judge(study, tmp_path):
    from cpnet_lab.study import run_study

    folder = tmp_path / "s"
    shutil.copytree(study / "recordings", folder / "recordings")
    quick = {"figures": False}                    # the figures of run_study are tested in test_study.py
    widget = judging_widget(folder, "anna", min_view_s=0, autoplay=False, study_options=quick)
    order = {f"T{k}": k for k in range(1, 11)}
    while widget.judgments.next_trial is not None:
        trial = widget.judgments.next_trial
        widget.choose("left" if order[trial.left] < order[trial.right] else "right")
    assert "45 / 45" in widget.progress.value and widget.stage.layout.display == "none"
    assert widget.result is not None
    expected = run_study(folder, judge="anna", progress=False, out=tmp_path / "again", figures=False)
    assert widget.result.optimum == expected.optimum
    assert widget.result.cpnet.parents == expected.cpnet.parents
    summary = widget.result_box.children[0].value
    assert expected.optimum in summary and "45 pairs judged" in summary
    assert bytes(widget.result_box.children[1].value[:4]) == PNG
    reopened = judging_widget(folder, "anna", study_options=quick)
    assert reopened.result.optimum == expected.optimum and reopened.judgments.done
    assert len(JudgmentsFile(folder, "anna").rows) == 45
