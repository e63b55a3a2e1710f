"""paths, figures, rng and errata: the modules beside the pipeline."""

import numpy as np
import pandas as pd
import pytest
import matplotlib.pyplot as plt

from cpnet_lab import errata
from cpnet_lab import figures
from cpnet_lab import paths
from cpnet_lab import rng
from cpnet_lab.errors import CpnetLabError, InputError


def test_project_root_holds_the_layout():
    root = paths.project_root()
    for name in ("pyproject.toml", "environment.txt", "notebooks", "cpnet_lab", "data", "figures"):
        assert (root / name).exists(), name
    assert paths.raw_dir() == root / "data" / "raw"


def test_environment_variables_move_directories(tmp_path, monkeypatch):
    monkeypatch.setenv("CPNET_LAB_FIGURES", str(tmp_path / "figs"))
    monkeypatch.setenv("CPNET_LAB_DATA", str(tmp_path / "d"))
    assert paths.figures_dir() == (tmp_path / "figs").resolve()
    assert paths.derived_dir() == (tmp_path / "d" / "derived").resolve()
    monkeypatch.setenv("CPNET_LAB_ROOT", str(tmp_path / "missing"))
    with pytest.raises(CpnetLabError, match="CPNET_LAB_ROOT"):
        paths.project_root()


def test_ensure_dir_refuses_raw(tmp_path, monkeypatch):
    monkeypatch.setenv("CPNET_LAB_DATA", str(tmp_path))
    with pytest.raises(CpnetLabError, match="immutable"):
        paths.ensure_dir(paths.raw_dir() / "sub")
    assert paths.ensure_dir(tmp_path / "derived").is_dir()


def _figure():
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1, 2], [0, 1, 4], label="q")
    ax.set_title("P / Q")
    ax.legend()
    return fig


def test_figures_are_byte_for_byte_reproducible(tmp_path):
    first = figures.save(_figure(), "demo", directory=tmp_path / "a")
    second = figures.save(_figure(), "demo", directory=tmp_path / "b")
    assert [p.name for p in first] == ["demo.png", "demo.pdf"]
    for a, b in zip(first, second):
        assert a.read_bytes() == b.read_bytes(), a.name
    assert b"CreationDate" not in first[1].read_bytes()
    plt.close("all")


def test_figure_names_and_formats_are_checked(tmp_path):
    fig = _figure()
    for bad in ("../x", "a/b", "x.png", ""):
        with pytest.raises(InputError, match="figure name"):
            figures.save(fig, bad, directory=tmp_path)
    with pytest.raises(InputError, match="format"):
        figures.save(fig, "ok", formats=("jpg",), directory=tmp_path)
    with pytest.raises(InputError, match="Figure"):
        figures.save("not a figure", "ok", directory=tmp_path)
    plt.close("all")


def test_tables_are_reproducible(tmp_path):
    table = pd.DataFrame({"P1": [0, 1], "score": [0.5, 1 / 3]}, index=pd.Index(["T1", "T2"], name="tag"))
    csv, tex = figures.save_table(table, "t", latex=True, directory=tmp_path)
    assert csv.read_text().splitlines()[0] == "tag,P1,score"
    assert "0.333333" in csv.read_text()
    assert "\\begin{tabular}" in tex.read_text()
    with pytest.raises(InputError):
        figures.save_table([1, 2], "t", directory=tmp_path)


def test_rng_is_seeded_and_validated():
    assert rng.make_rng(3).integers(0, 1000, 5).tolist() == rng.make_rng(3).integers(0, 1000, 5).tolist()
    assert rng.make_rng(None).random() == rng.make_rng(rng.DEFAULT_SEED).random()
    g = np.random.default_rng(1)
    assert rng.make_rng(g) is g
    for bad in (-1, 1.5, "1", True):
        with pytest.raises(InputError):
            rng.make_rng(bad)
    a, b = rng.spawn(0, 2)
    assert a.random() != b.random()


def test_errata_table_is_well_formed():
    frame = errata.table()
    assert list(frame.columns) == ["module", "where", "kind", "paper", "ours", "why"]
    assert frame.index.is_unique
    assert set(frame["kind"]) <= {"erratum", "interpretation", "reconstruction"}
    with pytest.raises(ValueError):
        errata.Erratum("k", "w", "typo", "p", "o", "y")
    with pytest.raises(ValueError, match="unknown stage or module"):
        errata.table("nonexistent")
