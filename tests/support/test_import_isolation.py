"""Computing code never loads matplotlib or ipywidgets: importing a stage loads neither."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import cpnet_lab

ROOT = Path(cpnet_lab.__file__).parent.parent
GUI = ("matplotlib", "ipywidgets")

def _gui_modules_after_import(stage: str) -> list[str]:
    code = "\n".join(["import json, sys", f"import cpnet_lab.{stage}",
                      f"print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] in {GUI!r})))"])
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          cwd=ROOT, timeout=120)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("stage", cpnet_lab.STAGES)
def test_importing_a_stage_loads_no_plotting_or_widget_library(stage):
    loaded = _gui_modules_after_import(stage)
    assert loaded == [], f"import cpnet_lab.{stage} loads {loaded[:5]}"


def test_the_check_sees_a_plotting_import():
    code = "import json, sys, matplotlib\n" \
           f"print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] in {GUI!r})))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert "matplotlib" in json.loads(done.stdout)
