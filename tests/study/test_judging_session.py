"""The judging schedule and the durable judgments file (cpnet_lab.study.judging)."""

from __future__ import annotations

import csv
import itertools
import os
import shutil
import signal
import subprocess
import sys
import textwrap
from collections import Counter
from datetime import datetime, timezone
from pathlib import Path

import networkx as nx
import pytest

from cpnet_lab.errors import CpnetLabError, DataFileError, InputError
from cpnet_lab.study import judging
from cpnet_lab.study.judging import COLUMNS, JudgmentsFile, design_pairs, judgments_asked, make_schedule

ROOT = Path(__file__).resolve().parents[2]


def _study(tmp_path, names=None) -> Path:
    folder = tmp_path / "study"
    (folder / "recordings").mkdir(parents=True)
    if names is None:
        for k in range(1, 11):
            shutil.copy(ROOT / "data" / "raw" / f"learn10_T{k}.json", folder / "recordings" / f"T{k}.json")
    else:
        for name in names:
            (folder / "recordings" / f"{name}.csv").write_text("t,x,y,z\n")
    return folder


def _score(name: str) -> int:
    return int(name.lstrip("TR"))


def _judge_all(judgments: JudgmentsFile):
    while judgments.next_trial is not None:
        trial = judgments.next_trial
        judgments.record("left" if _score(trial.left) < _score(trial.right) else "right")


# -- the design --------------------------------------------------------------------------------

def test_all_pairs_up_to_the_limit():
    assert judgments_asked(10) == 45 and judgments_asked(12) == 66
    assert judgments_asked(13, all_pairs_limit=13) == 78
    assert design_pairs(4) == [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]


@pytest.mark.parametrize("n, k", [(13, 11), (13, 4), (14, 5), (15, 5), (20, 3), (21, 6), (30, 11), (17, 2)])
def test_cyclic_design_is_balanced_and_connected(n, k):
    pairs = design_pairs(n, k)
    assert len(set(pairs)) == len(pairs) and all(i < j for i, j in pairs)
    degree = Counter(itertools.chain.from_iterable(pairs))
    assert set(degree) == set(range(n))
    assert max(degree.values()) == k and min(degree.values()) >= k - 1
    assert sum(degree.values()) == 2 * len(pairs) == n * k - (n * k) % 2
    graph = nx.Graph(pairs)
    assert nx.is_connected(graph)
    assert judgments_asked(n, all_pairs_limit=12, per_reach=k) == len(pairs)


def test_default_design_above_the_limit():
    schedule = make_schedule([f"R{k}" for k in range(20)], seed=3)
    assert schedule.per_reach == 11 and len(schedule) == 110
    assert "11 comparisons per reach" in schedule.design
    shown = Counter(itertools.chain.from_iterable((t.left, t.right) for t in schedule.trials))
    assert set(shown.values()) == {11}
    assert len({frozenset((t.left, t.right)) for t in schedule.trials}) == 110


def test_design_bad_input():
    with pytest.raises(InputError, match="per_reach"):
        judgments_asked(20, per_reach=1)
    with pytest.raises(InputError, match="number of reaches"):
        design_pairs(1)
    with pytest.raises(InputError, match="all_pairs_limit"):
        judgments_asked(5, all_pairs_limit=0)


# -- the schedule ------------------------------------------------------------------------------

def test_schedule_is_reproducible_from_the_seed_and_randomised_by_it():
    names = [f"T{k}" for k in range(1, 11)]
    a, b = make_schedule(names, 11), make_schedule(list(reversed(names)), 11)
    assert a == b
    c = make_schedule(names, 12)
    assert [(t.left, t.right) for t in a.trials] != [(t.left, t.right) for t in c.trials]
    assert a.fingerprint != c.fingerprint
    assert {frozenset((t.left, t.right)) for t in a.trials} == {frozenset(p) for p in itertools.combinations(names, 2)}
    lefts = sum(t.left < t.right for t in a.trials)
    assert 0 < lefts < len(a)                      # sides really drawn
    assert [t.index for t in a.trials] == list(range(45))


def test_judge_seed_is_deterministic_and_names_are_checked():
    assert judging.judge_seed("anna") == judging.judge_seed("anna")
    assert judging.judge_seed("anna") != judging.judge_seed("anne")
    for bad in ("", "../x", "a b", ".hidden", 3):
        with pytest.raises(InputError, match="judge"):
            judging.judge_seed(bad)
    with pytest.raises(InputError, match="distinct"):
        make_schedule(["A", "A", "B"], 1)


# -- the file ----------------------------------------------------------------------------------

def test_record_writes_every_judgment_with_its_schedule(tmp_path):
    folder = _study(tmp_path)
    judgments = JudgmentsFile(folder, "anna")
    assert judgments.seed == judging.judge_seed("anna") and judgments.progress == (0, 45)
    assert not judgments.path.exists()
    when = datetime(2026, 5, 1, 12, 0, tzinfo=timezone.utc)
    first = judgments.next_trial
    row = judgments.record("right", time=when)
    assert (row["better"], row["worse"]) == (first.right, first.left)
    with open(judgments.path, newline="") as handle:
        lines = list(csv.DictReader(handle))
    assert tuple(lines[0]) == COLUMNS
    assert lines == [row] and row["time"] == "2026-05-01T12:00:00+00:00" and row["chosen"] == "right"
    _judge_all(judgments)
    assert judgments.done and judgments.next_trial is None
    reopened = JudgmentsFile(folder, "anna")
    assert reopened.done and reopened.rows == judgments.rows
    assert {frozenset(p) for p in reopened.pairs()} == {frozenset(p) for p in
                                                       itertools.combinations(judging.reach_names(folder), 2)}
    with pytest.raises(InputError, match="every pair"):
        reopened.record("left")
    with pytest.raises(InputError, match="left' or 'right"):
        JudgmentsFile(folder, "bert").record("up")


def test_resume_at_the_first_pair_not_judged(tmp_path):
    folder = _study(tmp_path, [f"R{k}" for k in range(6)])
    judgments = JudgmentsFile(folder, "anna", seed=5)
    for _ in range(4):
        judgments.record("left")
    again = JudgmentsFile(folder, "anna", seed=5)
    assert again.progress == (4, 15) and again.next_trial == judgments.schedule.trials[4]


def test_undo_rewrites_atomically(tmp_path):
    folder = _study(tmp_path, ["A", "B", "C", "D"])
    judgments = JudgmentsFile(folder, "anna")
    assert judgments.undo() is None
    judgments.record("left")
    second = judgments.record("left")
    inode = judgments.path.stat().st_ino
    assert judgments.undo() == second
    assert judgments.path.stat().st_ino != inode             # a new file replaced the old one
    assert JudgmentsFile(folder, "anna").rows == judgments.rows and len(judgments.rows) == 1
    judgments.record("right")
    assert JudgmentsFile(folder, "anna").rows[1]["chosen"] == "right"
    assert [p.name for p in judgments.path.parent.iterdir()] == ["anna.csv"]   # no temporary left behind
    judgments.undo()
    judgments.undo()
    assert not judgments.path.exists() and JudgmentsFile(folder, "anna").progress == (0, 6)


def test_a_file_written_outside_the_widget_is_read_never_changed(tmp_path):
    folder = _study(tmp_path, ["A", "B", "C"])
    (folder / "judgments").mkdir()
    target = folder / "judgments" / "anna.csv"
    target.write_text("better,worse,note\nA,B,sure\nC,B,\n")
    judgments = JudgmentsFile(folder, "anna")
    assert judgments.outside == [("A", "B"), ("C", "B")] and judgments.pairs() == judgments.outside
    assert judgments.done and judgments.progress == (2, 2) and judgments.next_trial is None
    for action in (lambda: judgments.record("left"), judgments.undo):
        with pytest.raises(InputError, match="anna.csv was not written by the judging widget"):
            action()
    assert target.read_text() == "better,worse,note\nA,B,sure\nC,B,\n"
    target.write_text("better,worse\n")
    with pytest.raises(DataFileError, match="anna.csv: a header and no judgment"):
        JudgmentsFile(folder, "anna")


def test_torn_last_line_is_dropped_and_the_pair_asked_again(tmp_path):
    folder = _study(tmp_path, ["A", "B", "C", "D"])
    judgments = JudgmentsFile(folder, "anna")
    judgments.record("left")
    judgments.record("right")
    complete = judgments.path.read_bytes()
    third = judgments.next_trial
    partial = judging._line({**judgments.rows[0], "trial": "2", "left": third.left, "right": third.right})[:-9]
    with open(judgments.path, "ab") as handle:
        handle.write(partial.encode())
    reopened = JudgmentsFile(folder, "anna")
    assert reopened.dropped == partial and reopened.progress == (2, 6) and reopened.next_trial == third
    assert judgments.path.read_bytes() == complete
    # a header torn in its first write: nothing was judged
    judgments.path.write_bytes(b"better,wor")
    fresh = JudgmentsFile(folder, "anna")
    assert fresh.progress == (0, 6) and fresh.dropped == "better,wor"
    assert not judgments.path.exists()


def test_bad_files_name_the_file(tmp_path):
    folder = _study(tmp_path, ["A", "B", "C", "D"])
    target = folder / "judgments" / "anna.csv"
    judgments = JudgmentsFile(folder, "anna", seed=1)
    judgments.record("left")
    judgments.record("left")
    good = target.read_text()
    with pytest.raises(DataFileError, match="anna.csv.*another schedule.*seed 1"):
        JudgmentsFile(folder, "anna", seed=2)
    (folder / "recordings" / "E.csv").write_text("t,x,y,z\n")
    with pytest.raises(DataFileError, match="anna.csv, line 2: from another schedule"):
        JudgmentsFile(folder, "anna", seed=1)
    (folder / "recordings" / "E.csv").unlink()
    cases = {
        "better,worse,trial,notes\nA,B,0,x\n": r"anna.csv: columns better,worse,trial,notes .*unknown \['notes'\]",
        "": "anna.csv: empty",
        good + good.splitlines()[-1] + "\n": "anna.csv, line 4: trial '1', expected 2",
        good.replace(",left,1,", ",up,1,"): "chosen must be left or right",
        good.replace(",left,1,", ",right,1,"): "disagree with chosen",
        good.rstrip("\n").rsplit("\n", 1)[0] + "\nA,B\n": "line 3: 2 fields",
        "\xff\xfe": "not UTF-8",
    }
    for text, message in cases.items():
        target.write_bytes(text.encode("latin-1") if text == "\xff\xfe" else text.encode())
        with pytest.raises(DataFileError, match=message):
            JudgmentsFile(folder, "anna", seed=1)
    row = dict(zip(COLUMNS, next(csv.reader([good.splitlines()[1]]))))
    swapped = {**row, "left": row["right"], "right": row["left"]}
    target.write_text(",".join(COLUMNS) + "\n" + judging._line(swapped))
    with pytest.raises(DataFileError, match="is not trial 0"):
        JudgmentsFile(folder, "anna", seed=1)
    assert issubclass(DataFileError, CpnetLabError)


def test_study_folder_errors(tmp_path):
    with pytest.raises(InputError, match="no recordings folder"):
        JudgmentsFile(tmp_path, "anna")
    folder = _study(tmp_path, ["A"])
    with pytest.raises(InputError, match="1 recording"):
        judging.reach_names(folder)
    (folder / "recordings" / "A.json").write_text("{}")
    with pytest.raises(InputError, match="'A'"):
        judging.reach_names(folder)


# -- a killed process --------------------------------------------------------------------------

_WORKER = textwrap.dedent("""
    import sys, time
    from cpnet_lab.study.judging import JudgmentsFile
    judgments = JudgmentsFile(sys.argv[1], "anna")
    print("start", judgments.progress[0], flush=True)
    while judgments.next_trial is not None:
        trial = judgments.next_trial
        judgments.record("left" if int(trial.left[1:]) < int(trial.right[1:]) else "right")
        print("judged", trial.index, flush=True)
        time.sleep(0.02)
""")


def test_a_killed_judging_process_loses_nothing_and_duplicates_nothing(tmp_path):
    folder = _study(tmp_path)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    confirmed = []
    for round_, stop_after in enumerate((7, 15, 40)):
        worker = subprocess.Popen([sys.executable, "-c", _WORKER, str(folder)], stdout=subprocess.PIPE, text=True,
                                  env=env)
        start = int(worker.stdout.readline().split()[1])
        assert start == len(confirmed)                      # resumed at the first pair not judged
        for line in worker.stdout:
            confirmed.append(int(line.split()[1]))
            if len(confirmed) >= stop_after:
                break
        worker.send_signal(signal.SIGKILL)
        worker.wait(timeout=30)
        worker.stdout.close()
        assert worker.returncode == -signal.SIGKILL
        on_disk = JudgmentsFile(folder, "anna")
        # every judgment reported was on disk; at most the one being written after it is extra
        assert len(confirmed) <= on_disk.progress[0] <= len(confirmed) + 1, round_
        confirmed = list(range(on_disk.progress[0]))
    judgments = JudgmentsFile(folder, "anna")
    _judge_all(judgments)
    rows = JudgmentsFile(folder, "anna").rows
    assert [int(r["trial"]) for r in rows] == list(range(45))
    pairs = Counter(frozenset((r["better"], r["worse"])) for r in rows)
    assert len(pairs) == 45 and set(pairs.values()) == {1}
    assert all(_score(r["better"]) < _score(r["worse"]) for r in rows)


def test_working_copy_is_made_once_and_never_overwritten(tmp_path):
    source = _study(tmp_path, ["A", "B"])
    (source / "study.toml").write_text("")
    (source / "results").mkdir()
    (source / "judgments").mkdir()
    (source / "judgments" / "shipped.csv").write_text("better,worse\nA,B\n")
    target = judging.working_copy(source, tmp_path / "build" / "copy")
    assert sorted(p.name for p in target.iterdir()) == ["judgments", "recordings", "study.toml"]
    JudgmentsFile(target, "anna").record("left")
    (source / "recordings" / "C.csv").write_text("t,x,y,z\n")
    again = judging.working_copy(source, target)
    assert again == target and (target / "judgments" / "anna.csv").exists()
    assert not (target / "recordings" / "C.csv").exists() and not (source / "judgments" / "anna.csv").exists()
    (tmp_path / "other").mkdir()
    with pytest.raises(DataFileError, match="not a study folder"):
        judging.working_copy(source, tmp_path / "other")
    with pytest.raises(DataFileError, match="no recordings"):
        judging.working_copy(tmp_path / "other", tmp_path / "x")


def test_outside_files_are_read_whole_whatever_their_line_ends(tmp_path):
    folder = _study(tmp_path, ["A", "B", "C"])
    (folder / "judgments").mkdir()
    target = folder / "judgments" / "anna.csv"
    for data in (b"better,worse\nA,B\nC,B", b"\xef\xbb\xbfbetter,worse\r\nA,B\r\nC,B\r\n", b"worse,better\nB,A\nB,C\n"):
        target.write_bytes(data)
        assert JudgmentsFile(folder, "anna").outside == [("A", "B"), ("C", "B")]
        assert target.read_bytes() == data
    target.write_bytes(b"better,worse")
    with pytest.raises(DataFileError, match="a header and no judgment"):
        JudgmentsFile(folder, "anna")
    assert target.read_bytes() == b"better,worse"


def test_a_file_changed_by_someone_else_is_not_written(tmp_path):
    folder = _study(tmp_path, ["A", "B", "C"])
    first, second = JudgmentsFile(folder, "anna"), JudgmentsFile(folder, "anna")
    first.record("left")
    with pytest.raises(DataFileError, match="anna.csv: changed by someone else"):
        second.record("left")
    first.record("right")
    stale = JudgmentsFile(folder, "anna")
    first.undo()
    with pytest.raises(DataFileError, match="changed by someone else"):
        stale.undo()
    assert JudgmentsFile(folder, "anna").progress == (1, 3)
