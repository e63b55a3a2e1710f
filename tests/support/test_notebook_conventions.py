"""Every notebook of the series follows the conventions of README.md."""

import json

import pytest

from cpnet_lab import paths
from cpnet_lab.errors import NotebookError
from cpnet_lab.notebook_conventions import check_notebook

NOTEBOOKS = sorted(paths.notebooks_dir().glob("*.ipynb"))


def test_series_exists():
    assert NOTEBOOKS, "notebooks/ holds no notebook"
    names = [p.name for p in NOTEBOOKS]
    assert all(n[:2].isdigit() and n[2] == "_" for n in names), names


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_follows_conventions(notebook):
    assert check_notebook(notebook) == []


def _write(tmp_path, cells, kernel="python3", stored=True):
    """A notebook file; ``stored=True`` writes it as JupyterLab saves it (cell ids, sorted keys)."""
    from cpnet_lab.notebook_conventions import stored_form

    cells = [{"id": f"c{k}", **cell} for k, cell in enumerate(cells)]
    nb = {"nbformat": 4, "nbformat_minor": 5, "metadata": {"kernelspec": {"name": kernel}}, "cells": cells}
    path = tmp_path / "99_x.ipynb"
    # outputs and counts would be stripped by the stored form: such notebooks are written as given
    stored = stored and kernel == "python3" and not any(c.get("outputs") or c.get("execution_count")
                                                        for c in cells)
    text = stored_form(nb) if stored else json.dumps(nb)
    path.write_text(text, encoding="utf-8")
    return path


def test_a_notebook_not_in_its_stored_form_is_reported_and_fixed(tmp_path):
    from cpnet_lab.notebook_conventions import main

    good = _write(tmp_path, [{"cell_type": "markdown", "metadata": {}, "source": "# T\n\nRun time: 1 s."}])
    stored = good.read_text(encoding="utf-8")
    good.write_text(json.dumps(json.loads(stored)), encoding="utf-8")     # same content, other layout
    assert any("stored as JupyterLab saves it" in p for p in check_notebook(good))
    main(["--fix", str(good)])
    assert good.read_text(encoding="utf-8") == stored
    assert not any("stored as JupyterLab saves it" in p for p in check_notebook(good))


def _md(text):
    return {"cell_type": "markdown", "metadata": {}, "source": text}


def _code(text, tags=(), outputs=(), count=None):
    return {"cell_type": "code", "metadata": {"tags": list(tags)}, "source": text,
            "outputs": list(outputs), "execution_count": count}


GOOD = [
    _md("# Title\n\nReproduces eq. 1. Run time: 2 s."),
    _code("alpha1 = 0.1", tags=["parameters"]),
    _code("from cpnet_lab import paths\nx = [i for i in range(3)]"),
    _md("## Summary\n\nDone.\n\n## Things to try\n\n- more"),
]


def test_checker_accepts_a_good_notebook(tmp_path):
    assert check_notebook(_write(tmp_path, GOOD)) == []


@pytest.mark.parametrize(
    "mutate, expected",
    [
        (lambda c: c.__setitem__(2, _code("from cpnet_lab import x", outputs=[{"a": 1}])), "stored outputs"),
        (lambda c: c.__setitem__(2, _code("from cpnet_lab import x", count=3)), "execution count"),
        (lambda c: c.__setitem__(1, _code("alpha1 = 0.1")), "tagged 'parameters', found 0"),
        (lambda c: c.append(_code("y = 1", tags=["parameters"])), "found 2"),
        (lambda c: c.__setitem__(2, _code("from cpnet_lab import x\ndef f():\n    pass")), "defines 'f'"),
        (lambda c: c.__setitem__(2, _code("from cpnet_lab import x\nclass A: pass")), "defines 'A'"),
        (lambda c: c.__setitem__(2, _code("import numpy")), "no import from cpnet_lab"),
        (lambda c: c.__setitem__(2, _code("from cpnet_lab import x\nimport sys; sys.path.insert(0, '')")), "sys.path"),
        (lambda c: c.__setitem__(2, _code("from cpnet_lab import x\nopen('../data/raw/a.json')")), "relative path"),
        (lambda c: c.__setitem__(0, _md("Title\n\nRun time 1 s")), "H1"),
        (lambda c: c.__setitem__(0, _md("# Title")), "run time"),
        (lambda c: c.__setitem__(3, _md("## Summary")), "Things to try"),
    ],
)
def test_checker_reports_each_violation(tmp_path, mutate, expected):
    cells = [dict(c) for c in GOOD]
    mutate(cells)
    problems = check_notebook(_write(tmp_path, cells))
    assert any(expected in p for p in problems), problems


def test_checker_reports_wrong_kernel(tmp_path):
    assert any("kernelspec" in p for p in check_notebook(_write(tmp_path, GOOD, kernel="ir")))


def test_checker_rejects_invalid_json(tmp_path):
    bad = tmp_path / "bad.ipynb"
    bad.write_text("{not json")
    with pytest.raises(NotebookError, match="bad.ipynb"):
        check_notebook(bad)


def test_magics_are_ignored_by_the_parser(tmp_path):
    cells = [dict(c) for c in GOOD]
    cells[2] = _code("%matplotlib inline\nfrom cpnet_lab import paths")
    assert check_notebook(_write(tmp_path, cells)) == []
