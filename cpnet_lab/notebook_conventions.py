"""Checks that a notebook of the series follows its conventions.

Used by ``tests/support/test_notebook_conventions.py``; importable so a contributor can
check a new notebook before committing::

    python -m cpnet_lab.notebook_conventions notebooks/04_*.ipynb

Conventions (see README.md, "Writing a notebook"):

* valid nbformat 4 JSON, kernelspec ``python3``;
* stored clean: no outputs, no execution counts;
* the first cell is Markdown starting with an H1 title, and the opening
  Markdown says what it reproduces and its run time;
* exactly one code cell tagged ``parameters``;
* code imports from ``cpnet_lab`` and defines no functions or classes
  (logic lives in the package), never edits ``sys.path`` and never spells a
  relative data path such as ``"../data"``;
* the last Markdown cell holds a summary and "Things to try".
"""

from __future__ import annotations

import ast
import json
import re
import sys
from pathlib import Path

from cpnet_lab.errors import NotebookError

__all__ = ["check_notebook", "parameters_source", "parameter_defaults", "strip_before_save",
           "STORED_METADATA", "main"]

#: The notebook-level metadata every notebook of the series is stored with.
STORED_METADATA = {
    "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
    "language_info": {"name": "python"},
}

_RELATIVE_PATH = re.compile(r"""["']\.\.?/""")


def _source(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def _python_only(code: str) -> str:
    """Drop IPython magics and shell escapes so the rest parses as Python."""
    lines = []
    for line in code.splitlines():
        stripped = line.lstrip()
        lines.append("" if stripped.startswith(("%", "!")) else line)
    return "\n".join(lines)


def _is_parameters(cell) -> bool:
    return "parameters" in cell.get("metadata", {}).get("tags", []) and cell.get("cell_type") == "code"


def parameters_source(text: str):
    """The source of the cell tagged ``parameters`` of a notebook given as JSON text, or None.

    Raises
    ------
    NotebookError
        If ``text`` is not notebook JSON.

    Examples
    --------
    >>> parameters_source('{"cells": [{"cell_type": "code", "source": ["A = 1"],'
    ...                   ' "metadata": {"tags": ["parameters"]}}]}')
    'A = 1'
    """
    try:
        cells = json.loads(text).get("cells", [])
    except (TypeError, ValueError, AttributeError) as exc:
        raise NotebookError(f"not notebook JSON ({exc})") from exc
    tagged = [c for c in cells if isinstance(c, dict) and _is_parameters(c)]
    return _source(tagged[0]) if tagged else None


def parameter_defaults(text: str) -> dict:
    """``{name: value}`` of the literal assignments in a notebook's ``parameters`` cell.

    Names bound to anything but a Python literal (a call, an expression) are
    left out: their default cannot be known without running the notebook.

    Parameters
    ----------
    text : str
        The notebook as JSON text.

    Examples
    --------
    >>> cell = {"cell_type": "code", "metadata": {"tags": ["parameters"]},
    ...         "source": "ALPHA1 = None  # default\\nRATE = 1e3\\nX = f()"}
    >>> parameter_defaults(json.dumps({"cells": [cell]}))
    {'ALPHA1': None, 'RATE': 1000.0}
    """
    source = parameters_source(text)
    if source is None:
        return {}
    try:
        tree = ast.parse(_python_only(source))
    except SyntaxError as exc:
        raise NotebookError(f"parameters cell is not valid Python ({exc.msg})") from exc
    defaults = {}
    for node in tree.body:
        if not isinstance(node, ast.Assign):
            continue
        try:
            value = ast.literal_eval(node.value)
        except (ValueError, TypeError, SyntaxError, RecursionError):
            continue
        for target in node.targets:
            if isinstance(target, ast.Name):
                defaults[target.id] = value
    return defaults


def check_notebook(path: Path) -> list[str]:
    """Return the list of convention violations of one notebook (empty if none).

    Parameters
    ----------
    path : pathlib.Path
        The ``.ipynb`` file.

    Raises
    ------
    NotebookError
        If the file is not valid notebook JSON at all.
    """
    path = Path(path)
    try:
        nb = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise NotebookError(f"{path}: not a readable notebook ({exc})") from exc
    problems: list[str] = []
    if nb.get("nbformat") == 4 and path.read_text(encoding="utf-8") != stored_form(nb):
        problems.append("not stored as JupyterLab saves it (key order, cell ids, metadata): "
                        "run python -m cpnet_lab.notebook_conventions --fix " + path.name)
    if nb.get("nbformat") != 4:
        problems.append("nbformat is not 4")
    if nb.get("metadata", {}).get("kernelspec", {}).get("name") != "python3":
        problems.append("kernelspec name is not 'python3'")
    cells = nb.get("cells", [])
    if not cells:
        return problems + ["notebook has no cells"]
    first = cells[0]
    if first.get("cell_type") != "markdown" or not _source(first).lstrip().startswith("# "):
        problems.append("first cell is not a Markdown H1 title")
    opening = "\n".join(_source(c) for c in cells[:3] if c.get("cell_type") == "markdown")
    if not re.search(r"run\s*time", opening, re.IGNORECASE):
        problems.append("opening Markdown does not state the run time")
    code_cells = [c for c in cells if c.get("cell_type") == "code"]
    for i, cell in enumerate(code_cells):
        if cell.get("outputs"):
            problems.append(f"code cell {i} has stored outputs")
        if cell.get("execution_count") is not None:
            problems.append(f"code cell {i} has an execution count")
    tagged = [c for c in cells if "parameters" in c.get("metadata", {}).get("tags", [])]
    if len(tagged) != 1 or tagged[0].get("cell_type") != "code":
        problems.append(f"expected exactly one code cell tagged 'parameters', found {len(tagged)}")
    code = "\n\n".join(_source(c) for c in code_cells)
    if not re.search(r"^\s*(from\s+cpnet_lab[\s.]|import\s+cpnet_lab)", code, re.MULTILINE):
        problems.append("no import from cpnet_lab")
    if "sys.path" in code:
        problems.append("code touches sys.path")
    if _RELATIVE_PATH.search(code):
        problems.append("code spells a relative path; use cpnet_lab.paths")
    for i, cell in enumerate(code_cells):
        try:
            tree = ast.parse(_python_only(_source(cell)))
        except SyntaxError as exc:
            problems.append(f"code cell {i} is not valid Python ({exc.msg}, line {exc.lineno})")
            continue
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                problems.append(f"code cell {i} defines {node.name!r}: move logic into cpnet_lab")
    last_md = [c for c in cells if c.get("cell_type") == "markdown"]
    if not last_md or not re.search(r"things to try", _source(last_md[-1]), re.IGNORECASE):
        problems.append("last Markdown cell has no 'Things to try'")
    if last_md and not re.search(r"summary", _source(last_md[-1]), re.IGNORECASE):
        problems.append("last Markdown cell has no summary")
    return problems


def strip_before_save(model, path=None, contents_manager=None, **kwargs):
    """Jupyter server pre-save hook: write notebooks to disk as the repository stores them.

    ``make lab`` installs it (``--ContentsManager.pre_save_hook``), so that a
    save or an autosave in JupyterLab writes the notebook without outputs and
    execution counts and with :data:`STORED_METADATA` (the kernel would write
    its own display name and language details): ``git status`` stays clean
    after Run All, while the outputs stay on the page until the tab is closed.
    The git filter (nbstripout, ``.gitattributes``) guards commits made
    from other editors.

    Parameters
    ----------
    model : dict
        The contents model being saved; changed in place when it is a notebook.
    path : str, optional
        The notebook's path relative to the server root (unused).
    contents_manager : object, optional
        The server's contents manager (unused).

    Examples
    --------
    >>> model = {"type": "notebook", "content": {"metadata": {"kernelspec": {"name": "python3"}},
    ...          "nbformat": 4, "nbformat_minor": 5, "cells": [{"cell_type": "code", "id": "a1",
    ...          "metadata": {}, "source": "1 + 1", "execution_count": 3,
    ...          "outputs": [{"output_type": "execute_result", "data": {"text/plain": "2"},
    ...                       "metadata": {}, "execution_count": 3}]}]}}
    >>> strip_before_save(model)
    >>> cell = model["content"]["cells"][0]
    >>> cell["outputs"], cell["execution_count"], cell["id"]
    ([], None, 'a1')
    >>> model["content"]["metadata"]["kernelspec"]["display_name"]
    'Python 3'
    """
    if not isinstance(model, dict) or model.get("type") != "notebook":
        return
    import copy

    import nbformat
    from nbstripout import strip_output

    notebook = nbformat.from_dict(model["content"])
    strip_output(notebook, keep_output=False, keep_count=False, keep_id=True)
    notebook.metadata.update(copy.deepcopy(STORED_METADATA))
    model["content"] = notebook


def stored_form(notebook: dict) -> str:
    """The text JupyterLab writes for a notebook under ``make lab``: stripped, keys sorted.

    Parameters
    ----------
    notebook : dict
        Notebook JSON (nbformat 4).

    Returns
    -------
    str
        What :func:`strip_before_save` followed by the server's ``nbformat.write`` puts on disk.

    Examples
    --------
    >>> nb = {"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": [
    ...       {"id": "a1", "cell_type": "markdown", "metadata": {}, "source": "# T"}]}
    >>> stored_form(nb).splitlines()[4]
    '   "id": "a1",'
    """
    import nbformat

    model = {"type": "notebook", "content": json.loads(json.dumps(notebook))}
    strip_before_save(model)
    text = nbformat.writes(model["content"], version=nbformat.NO_CONVERT)
    return text if text.endswith("\n") else text + "\n"


def main(argv: list[str] | None = None) -> int:
    """Check the notebooks named on the command line (``--fix``: first rewrite each in its stored form).

    Returns the exit status: 1 on any violation.
    """
    argv = sys.argv[1:] if argv is None else argv
    fix = "--fix" in argv
    argv = [name for name in argv if name != "--fix"]
    status = 0
    for name in argv:
        if fix:
            path = Path(name)
            path.write_text(stored_form(json.loads(path.read_text(encoding="utf-8"))), encoding="utf-8")
        for problem in check_notebook(Path(name)):
            print(f"{name}: {problem}")
            status = 1
    return status


if __name__ == "__main__":
    raise SystemExit(main())
