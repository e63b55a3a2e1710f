"""The overview helpers read the notebooks and figures they describe."""

import json

import matplotlib.pyplot as plt
import pytest

from cpnet_lab import figures
from cpnet_lab import series
from cpnet_lab.errors import NotebookError


def _notebook(path, title, paragraph):
    cells = [{"cell_type": "markdown", "metadata": {}, "source": f"# {title}\n\n{paragraph}"}]
    path.write_text(json.dumps({"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": cells}))


def test_notebook_index_reads_titles_and_run_times(tmp_path):
    _notebook(tmp_path / "02_b.ipynb", "02 — B", "Reproduces Fig. 4. Run time: about 30 s.")
    _notebook(tmp_path / "01_a.ipynb", "01 — A", "Reproduces eq. (1). Run time: 0.5 s.")
    (tmp_path / "scratch.ipynb").write_text("{}")          # not part of the series
    index = series.notebook_index(tmp_path)
    assert index["notebook"].tolist() == ["01_a.ipynb", "02_b.ipynb"]
    assert index["title"].tolist() == ["01 — A", "02 — B"]
    assert index["run time"].tolist() == ["0.5 s", "about 30 s"]


def test_notebook_index_of_the_real_series():
    index = series.notebook_index()
    assert "01_arm_model_and_dh.ipynb" in index["notebook"].tolist()
    assert (index["run time"] != "").all()


def test_notebook_index_rejects_broken_notebooks(tmp_path):
    (tmp_path / "01_x.ipynb").write_text("{broken")
    with pytest.raises(NotebookError, match="01_x.ipynb"):
        series.notebook_index(tmp_path)


def test_gallery_orders_paper_figures_first(tmp_path):
    for name in ("zz_extra", "fig2_dh_frames", "fig1_arm_model"):
        fig, ax = plt.subplots(figsize=(1, 1))
        figures.save(fig, name, formats=("png",), directory=tmp_path)
        plt.close(fig)
    table = series.gallery_table(tmp_path)
    assert table["name"].tolist() == ["fig1_arm_model", "fig2_dh_frames", "zz_extra"]
    assert table["paper"].iloc[2] == "(beyond the paper)"
    gallery = series.figure_gallery(directory=tmp_path, columns=2)
    assert len([a for a in gallery.axes if a.images]) == 2
    with pytest.raises(NotebookError, match="fig7"):
        series.figure_gallery(["fig7_optimal_trajectory"], directory=tmp_path)
    plt.close("all")


def test_recording_formats_name_real_readers():
    table = series.recording_formats()
    assert table["format"].tolist() == ["azure_json", "kinect_v2_csv", "xyz_csv", "c3d", "trc", "vicon_csv"]
    assert "joint='WRIST_RIGHT'" in table.loc[0, "options"]
    assert "units='m'" in table.loc[2, "options"]
    assert all("marker=None" in table.loc[k, "options"] and "up='+z'" in table.loc[k, "options"] for k in (3, 4, 5))
    assert set(series.RECORDING_FORMATS) == set(table["format"])
    assert table["holds"].str.len().min() > 20
    from cpnet_lab import recordings

    for name in table["reader"]:
        assert callable(getattr(recordings, name.split(".")[1]))


def _code_notebook(path, *sources):
    cells = [{"cell_type": "markdown", "metadata": {}, "source": "# T\n\nRun time: 1 s."}]
    cells += [{"cell_type": "code", "metadata": {}, "outputs": [], "execution_count": None, "source": s}
              for s in sources]
    path.write_text(json.dumps({"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": cells}))


def test_notebook_stages_reads_imports_attributes_and_the_front_door(tmp_path):
    _code_notebook(tmp_path / "01_a.ipynb", "from cpnet_lab import (errata, learning as L,\n    figures)",
                   "import cpnet_lab\nresult = cpnet_lab.reproduce_paper()\nx = cpnet_lab.validation.curves",
                   "from cpnet_lab.arm.dh import forward_kinematics")
    _code_notebook(tmp_path / "02_b.ipynb", "import cpnet_lab\ncpnet_lab.load_trajectory('x.csv')")
    (tmp_path / "notes.ipynb").write_text("{}")            # not part of the series
    assert series.notebook_stages(tmp_path / "01_a.ipynb") == ["arm", "learning", "reproduction", "validation"]
    assert series.notebook_stages(tmp_path / "02_b.ipynb") == ["recordings"]
    table = series.stage_table(tmp_path)
    import cpnet_lab

    assert table["stage"].tolist() == [f"cpnet_lab.{s}" for s in cpnet_lab.STAGES]
    users = dict(zip(table["stage"], table["notebooks"]))
    assert users["cpnet_lab.learning"] == "01" and users["cpnet_lab.recordings"] == "02"
    assert users["cpnet_lab.cpnet"] == ""
    assert table["what it does"].str.startswith("Stage").all()


def test_stage_table_of_the_real_series_covers_every_notebook():
    index = series.notebook_index()
    assert index["notebook"].str[:2].tolist() == [f"{k:02d}" for k in range(len(index))]
    assert "09_robustness_of_the_result.ipynb" in index["notebook"].tolist()
    table = series.stage_table()
    used = {n for cell in table["notebooks"] for n in cell.split(", ") if n}
    assert used == set(index["notebook"].str[:2])
