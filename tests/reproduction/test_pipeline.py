"""reproduce_paper and python -m cpnet_lab reproduce."""

import csv
import json
import subprocess
import sys

import pytest

from cpnet_lab.reproduction import dataset as D
from cpnet_lab.errors import DataFileError, InputError
from cpnet_lab.reproduction.pipeline import reproduce_paper
from cpnet_lab.__main__ import main


def test_reproduce_from_the_stored_encodings():
    result = reproduce_paper(source="dataset")
    assert result.source == "dataset"
    assert len(result.database) == 45
    assert result.optimum == "000001111"
    printed = result.table2[result.table2.printed]
    got = [(r.Variable, r.Condition, r.Preference) for r in printed.itertuples()]
    assert got == [
        ("P7", "/", "P7 = 1 ≻ P7 = 0"), ("P8", "/", "P8 = 1 ≻ P8 = 0"),
        ("P9", "/", "P9 = 1 ≻ P9 = 0"),
        ("P6", "P7 = 1 ∧ P8 = 1 ∧ P9 = 1", "P6 = 1 ≻ P6 = 0"),
    ] + [(f"P{i}", "P6 = 1", f"P{i} = 0 ≻ P{i} = 1") for i in range(1, 6)]
    net = result.cpnet
    assert {v: list(net.parents[v]) for v in net.variables} == D.FIG6_PARENTS
    best = net.optimal_outcome()
    assert "".join(str(best[v]) for v in net.variables) == "000001111"
    assert result.table1.shape == (6, 9)


def test_reproduce_options_and_bad_input():
    other = reproduce_paper(alpha2=0.9, source="dataset")
    assert other.learned.structure.label() != reproduce_paper(source="dataset").learned.structure.label()
    with pytest.raises(InputError, match="source must be one of"):
        reproduce_paper(source="web")

@pytest.mark.parametrize("kwargs, fragment", [
    ({"alpha1": "0.3"}, "alpha1 must be a number in \\[0, 1\\], got the str '0.3'"),
    ({"alpha2": float("nan")}, "alpha2 must be a number"),
    ({"alpha1": True}, "alpha1 must be a number"),
    ({"alpha2": 1.5}, "alpha2 must be a number"),
    ({"source": 3}, "source must be one of"),
    ({"source": "simulated", "kind": "ranking"}, "kind='ranking' is only available"),
    ({"kind": "scores", "source": "dataset"}, "kind must be one of"),
    ({"directory": 5, "source": "raw"}, "directory must be a path"),
])
def test_reproduce_bad_input(kwargs, fragment):
    with pytest.raises(InputError, match=fragment):
        reproduce_paper(**kwargs)


def test_ranking_option_and_raw_chain():
    assert reproduce_paper(D.RANKING_ALPHA1, D.RANKING_ALPHA2, source="dataset", kind="ranking").optimum == \
        "000001111"
    raw = reproduce_paper(source="raw")
    assert raw.source == "raw" and raw.optimum == "000001111"
    assert set(raw.database.pairs()) == set(reproduce_paper(source="dataset").database.pairs())


def test_raw_source_reports_missing_files(tmp_path):
    with pytest.raises(DataFileError, match="learn10_scores.csv: scores file not found"):
        reproduce_paper(source="raw", directory=tmp_path)
    with (tmp_path / D.RAW_SCORES_FILE).open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["file", "name", "score"])
        writer.writerow(["learn10_T1.json", "T1", 10])
    with pytest.raises(DataFileError, match="learn10_T1.json: recording listed"):
        reproduce_paper(source="raw", directory=tmp_path)
    (tmp_path / D.RAW_SCORES_FILE).write_text("file,name,score\nlearn10_T1.json,T1,inf\n", encoding="utf-8")
    with pytest.raises(DataFileError, match="row 1 score 'inf' is not finite"):
        reproduce_paper(source="raw", directory=tmp_path)
    (tmp_path / D.RAW_SCORES_FILE).write_text("file,name,score\nlearn10_T1.json,1x,3\n", encoding="utf-8")
    with pytest.raises(DataFileError, match="row 1 name '1x' is not a trajectory name"):
        reproduce_paper(source="raw", directory=tmp_path)
    # auto falls back to the stored encodings when there is no scores file
    assert reproduce_paper(source="auto", directory=tmp_path / "none").source == "dataset"


def test_command_line(capsys):
    assert main(["reproduce", "--source", "dataset"]) == 0
    out = capsys.readouterr().out
    assert "optimum: 000001111" in out and "P6 = 1 ≻ P6 = 0" in out
    assert main(["reproduce", "--source", "dataset", "--alpha1", "2"]) == 2
    assert "alpha1 must be a number" in capsys.readouterr().err
