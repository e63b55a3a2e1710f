"""Exported files are compared by content within stated tolerances (cpnet_lab.artifacts).

Both directions: a rerun whose floats moved by ~1e-12 leaves every file's bytes and `git status`
as they were; a real change (one wrong waypoint, one changed bar) is reported with the file and
the size of the difference, and the check fails.
"""

from __future__ import annotations

import dataclasses
import subprocess

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from cpnet_lab import artifacts, figures  # noqa: E402
from cpnet_lab.errors import CpnetLabError, InputError  # noqa: E402
from cpnet_lab.planning import minimum_jerk, replay, save_joint_trajectory, save_optimal_trajectory  # noqa: E402

HEIGHTS = np.array([3.0, 1.5, 2.25, 4.0])


def _git(repo, *args):
    return subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True, check=True).stdout


def _bars(heights):
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.bar(["a", "b", "c", "d"], heights, color="C0")
    ax.set_ylabel("score")
    return fig


def _path(noise=0.0, seed=0):
    path = minimum_jerk([0, 0, 0], [-0.05, 0.3, -0.38], duration=0.5, rate=100.0)
    wiggle = 1 + noise * np.random.default_rng(seed).standard_normal(path.position.shape)
    return dataclasses.replace(path, position=path.position * wiggle)


def _export(repo, noise=0.0, heights=HEIGHTS, path=None):
    """Every writer once: derived CSVs, a bar chart and a line plot (PNG, PDF), a table, a GIF."""
    from matplotlib.animation import FuncAnimation

    rng = np.random.default_rng(1)
    jitter = (lambda a: np.asarray(a) * (1 + noise * rng.standard_normal(np.shape(a))))
    path = _path(noise) if path is None else path
    save_optimal_trajectory(path)
    save_joint_trajectory(replay(path), "human_arm_joint_trajectory")
    out = repo / "figures"
    figures.save(_bars(jitter(heights)), "fig_bars", directory=out)
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot(path.t, path.position)
    figures.save(fig, "fig_path", directory=out)
    table = pd.DataFrame({"name": ["T1", "T2"], "score": jitter([0.5, 1 / 3])}).set_index("name")
    figures.save_table(table, "table_scores", latex=True, directory=out)
    fig, ax = plt.subplots(figsize=(2, 2))
    (line,) = ax.plot([], [])
    ax.set_xlim(0, 0.5)
    ax.set_ylim(-0.5, 0.5)
    animation = FuncAnimation(fig, lambda k: line.set_data(path.t[:10 * k + 2], path.position[:10 * k + 2, 1]),
                              frames=3)
    figures.save_animation(animation, "anim", fps=5, directory=out)
    plt.close("all")


@pytest.fixture
def repo(tmp_path, monkeypatch):
    """A git repository holding committed exports (figures/, data/derived/) made by the real writers."""
    monkeypatch.setenv("CPNET_LAB_DATA", str(tmp_path / "data"))
    _git(tmp_path, "init", "-q")
    _export(tmp_path)
    _git(tmp_path, "add", ".")
    _git(tmp_path, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "exports")
    return tmp_path


def _files(repo):
    return {p.relative_to(repo).as_posix(): p.read_bytes()
            for p in sorted(repo.rglob("*")) if p.is_file() and ".git" not in p.parts}


def test_a_rerun_with_floats_moved_by_1e_12_leaves_bytes_and_git_status_alone(repo, capsys):
    before = _files(repo)
    assert {"data/derived/optimal_trajectory.csv", "data/derived/human_arm_joint_trajectory.csv",
            "figures/fig_bars.png", "figures/fig_bars.pdf", "figures/table_scores.tex",
            "figures/anim.gif"} <= set(before)
    _export(repo, noise=1e-12)
    assert _files(repo) == before
    assert _git(repo, "status", "--porcelain") == ""
    assert artifacts.check(["figures", "data/derived"], repo=repo) == []


def test_perturbed_renderings_differ_in_bytes_but_compare_equal(tmp_path):
    """The comparisons themselves (not only identical bytes): CSV digits, PDF numbers, table numbers."""
    a = figures.save(_bars(HEIGHTS), "b", directory=tmp_path / "a")
    b = figures.save(_bars(HEIGHTS * (1 + 1e-7)), "b", directory=tmp_path / "b")
    for old, new in zip(a, b):
        assert artifacts.compare_files(old, new).same, new.name
    assert a[1].read_bytes() != b[1].read_bytes()          # the PDF's numbers moved (by ~1e-5 pt)
    assert "pt" in artifacts.compare_files(a[1], b[1]).detail
    plt.close("all")
    old = pd.DataFrame({"t": [0.0, 0.001], "x": [0.1234567, 2.0]}).to_csv(index=False).encode()
    new = pd.DataFrame({"t": [0.0, 0.001], "x": [0.1234568, 2.0000001]}).to_csv(index=False).encode()
    assert artifacts.compare(old, new, "t.csv").same


def test_one_wrong_waypoint_is_reported_with_file_column_and_size(repo, capsys):
    path = _path()
    position = path.position.copy()
    position[20, 1] += 1e-3                     # one waypoint 1 mm off (Kinect y: z of the subject frame)
    _export(repo, path=dataclasses.replace(path, position=position))
    results = dict(artifacts.check(["figures", "data/derived"], repo=repo))
    wrong = results["data/derived/optimal_trajectory.csv"]
    assert not wrong.same and wrong.detail.startswith("column z: 1 value(s)") and "row 20" in wrong.detail
    assert wrong.size == pytest.approx(1e-3, rel=1e-3)
    arm = results["data/derived/human_arm_joint_trajectory.csv"]          # the replay followed the waypoint
    assert not arm.same and "row 20" in arm.detail
    assert artifacts.main(["check", str(repo / "figures"), str(repo / "data/derived")]) == 1
    assert "DIFFERS data/derived/optimal_trajectory.csv: column z" in capsys.readouterr().out


def test_one_changed_bar_fails_the_check_with_rms_and_points(repo, capsys, monkeypatch):
    heights = HEIGHTS.copy()
    heights[2] = 3.0
    _export(repo, heights=heights)
    monkeypatch.chdir(repo)
    assert artifacts.main(["check", "figures", "data/derived"]) == 1
    printed = capsys.readouterr().out
    lines = {line.split()[1].rstrip(":"): line for line in printed.splitlines() if line.startswith("DIFFERS")}
    assert set(lines) == {"figures/fig_bars.png", "figures/fig_bars.pdf"}, printed
    assert "RMS difference" in lines["figures/fig_bars.png"]
    assert "pt" in lines["figures/fig_bars.pdf"] and "beyond tolerance" in lines["figures/fig_bars.pdf"]
    results = dict(artifacts.check(["figures"], repo=repo))
    assert results["figures/fig_bars.png"].size > 1.0               # RMS grey levels, well above 0.25
    assert results["figures/fig_bars.pdf"].size > 10                 # the bar's top moved by tens of points


def test_check_reports_new_and_deleted_files_and_passes_when_clean(repo, capsys, monkeypatch):
    monkeypatch.chdir(repo)
    assert artifacts.main(["check", "figures", "data/derived"]) == 0
    assert "are current" in capsys.readouterr().out
    (repo / "figures" / "fig_new.png").write_bytes((repo / "figures" / "fig_bars.png").read_bytes())
    (repo / "figures" / "table_scores.tex").unlink()
    results = dict(artifacts.check(["figures"], repo=repo))
    assert results["figures/fig_new.png"].detail.startswith("new file")
    assert results["figures/table_scores.tex"].detail == "deleted"
    assert artifacts.main(["check", "figures"]) == 1


def test_check_outside_git_is_an_error(tmp_path, capsys):
    with pytest.raises(CpnetLabError, match="not inside a git checkout"):
        artifacts.check(["figures"], repo=tmp_path)


def test_csv_rules():
    base = pd.DataFrame({"t": [0.0, 1.0], "name": ["a", "b"], "q1d": [0.0, 0.25]})
    csv = lambda frame: frame.to_csv(index=False).encode()          # noqa: E731
    other = base.assign(q1d=[3e-6, 0.25])                           # near 0: atol decides
    assert artifacts.compare(csv(base), csv(other), "kr210_joint_trajectory.csv").same      # velocity override
    changed = artifacts.compare(csv(base), csv(other), "plain.csv")
    assert not changed.same and "column q1d" in changed.detail and changed.size == pytest.approx(3e-6)
    assert "text differs" in artifacts.compare(csv(base), csv(base.assign(name=["a", "c"])), "x.csv").detail
    assert "columns differ" in artifacts.compare(csv(base), csv(base.rename(columns={"t": "s"})), "x.csv").detail
    assert "shape differs" in artifacts.compare(csv(base), csv(base.iloc[:1]), "x.csv").detail
    nan = base.assign(q1d=[np.nan, 0.25])
    assert artifacts.compare(csv(nan), csv(nan.assign(t=[0.0, 1.0 + 1e-12])), "x.csv").same
    assert "missing values" in artifacts.compare(csv(base), csv(nan), "x.csv").detail
    loose = artifacts.Tolerance(rtol=0.1)
    assert artifacts.compare(csv(base), csv(base.assign(q1d=[0.0, 0.26])), "x.csv", tolerance=loose).same


def test_images_and_pdfs_of_other_kinds_are_different(tmp_path):
    small = figures.save(_bars(HEIGHTS), "s", directory=tmp_path / "s")
    fig = _bars(HEIGHTS)
    fig.set_size_inches(4, 2)
    wide = figures.save(fig, "s", directory=tmp_path / "w")
    assert "size differs" in artifacts.compare_files(small[0], wide[0]).detail
    assert not artifacts.compare_files(small[1], wide[1]).same
    broken = artifacts.compare(small[1].read_bytes(), b"%PDF-1.4 not really", "x.pdf")
    assert not broken.same and "cannot be read" in broken.detail
    assert "not a readable image" in artifacts.compare(small[0].read_bytes(), b"xx", "x.png").detail
    plt.close("all")


def test_tex_numbers_within_tolerance_other_text_exact():
    row = b"T1 & 0.333333 \\\\\n"
    assert artifacts.compare(row, b"T1 & 0.333334 \\\\\n", "t.tex").same
    assert not artifacts.compare(row, b"T1 & 0.4 \\\\\n", "t.tex").same
    assert "text differs" in artifacts.compare(row, b"U1 & 0.333333 \\\\\n", "t.tex").detail
    assert not artifacts.compare(b"a", b"b", "notes.md").same


def test_bad_input_is_named():
    with pytest.raises(InputError, match="bytes"):
        artifacts.compare("text", b"x", "a.csv")
    with pytest.raises(InputError, match="no file"):
        artifacts.compare_files("/nonexistent/a.csv", "/nonexistent/b.csv")


def test_unchanged_files_keep_their_bytes_and_are_still_reported_saved(tmp_path):
    first = figures.save(_bars(HEIGHTS), "fig_bars", directory=tmp_path)
    stamp = [p.stat().st_mtime_ns for p in first]
    again = figures.save(_bars(HEIGHTS * (1 + 1e-12)), "fig_bars", directory=tmp_path)
    assert again.note == first.note and again.note.endswith("fig_bars.png, .pdf")
    assert again.unchanged == list(again) and [p.stat().st_mtime_ns for p in again] == stamp
    plt.close("all")
