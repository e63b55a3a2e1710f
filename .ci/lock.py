"""Resolve environment.txt: one clean venv per interpreter, pip freeze, merge with version markers.

Run through ``make lock``.  For every interpreter named on the command line, a temporary
virtualenv gets the pinned pip, setuptools, wheel, and pyproject.toml's ``dependencies`` plus every
``optional-dependencies`` extra; ``pip freeze --all`` (less pip itself) is that interpreter's lock.
The oldest interpreter resolves first, to the newest versions; the others resolve with its lock as
pip constraints, so that all versions share one set of pins wherever the packages allow it (same
numerics, same figures).  Where the constrained resolution fails (a pin without a wheel or support
for a newer Python), that interpreter resolves unconstrained and the script says so.  The locks are
merged into one requirements file: a pin shared by all interpreters is written plain, any other
carries ``; python_version == "3.x"``.  The file is only replaced when every interpreter resolved.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BOOTSTRAP = ("setuptools", "wheel")  # needed by the editable install with --no-build-isolation


def declared_requirements(pyproject: Path) -> list[str]:
    """pyproject's dependencies plus every extra, without the project itself, sorted, unique."""
    project = tomllib.loads(pyproject.read_text())["project"]
    reqs = list(project.get("dependencies", []))
    for extra in project.get("optional-dependencies", {}).values():
        reqs.extend(extra)
    return sorted(set(reqs), key=str.lower)


def canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def python_version(python: str) -> str:
    """``X.Y`` of an interpreter; a clear exit if it does not run."""
    try:
        return subprocess.run([python, "-c", "import sys; print('%d.%d' % sys.version_info[:2])"],
                              check=True, capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        raise SystemExit(f"lock: {python} does not run here; make lock needs one interpreter per "
                         "supported Python (name them with LOCK_PYTHONS=...)") from None


def resolve(python: str, pip_version: str, requirements: list[str],
            constraints: Path | None = None) -> dict[str, str] | None:
    """{canonical name: 'Name==version'} for one interpreter, or None if pip cannot resolve."""
    with tempfile.TemporaryDirectory(prefix="cpnet-lock-") as tmp:
        venv_python = str(Path(tmp) / "bin" / "python")
        subprocess.run([python, "-m", "venv", tmp], check=True)
        pip = [venv_python, "-m", "pip", "--quiet", "--disable-pip-version-check"]
        subprocess.run([*pip, "install", f"pip=={pip_version}"], check=True)
        extra = ["--constraint", str(constraints)] if constraints else []
        if subprocess.run([*pip, "install", "--upgrade", *extra, *BOOTSTRAP, *requirements]).returncode:
            if constraints:
                return None
            raise SystemExit(f"lock: pip could not install the declared dependencies with {python}")
        subprocess.run([*pip, "check"], check=True)
        frozen = subprocess.run([*pip, "freeze", "--all"], check=True, capture_output=True,
                                text=True).stdout.splitlines()
    pins = {}
    for line in frozen:
        name, sep, _ = line.partition("==")
        if not sep:
            raise SystemExit(f"lock: pip freeze with {python} gave a non-pin line {line!r}")
        if canonical(name) != "pip":
            pins[canonical(name)] = line
    return pins


def merge(locks: dict[str, dict[str, str]]) -> list[str]:
    """One requirement line per pin shared by all versions; marker lines for the rest."""
    versions = sorted(locks, key=lambda v: tuple(map(int, v.split("."))))
    names = sorted({n for pins in locks.values() for n in pins},
                   key=lambda n: (n not in BOOTSTRAP, n))
    lines = []
    for name in names:
        pins = [locks[v].get(name) for v in versions]
        if all(p == pins[0] for p in pins):
            lines.append(pins[0])
            continue
        lines.extend(f'{p} ; python_version == "{v}"' for v, p in zip(versions, pins) if p)
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pythons", nargs="+", help="interpreters to resolve on, one per version")
    parser.add_argument("--pip", required=True, help="pip version the venvs use")
    parser.add_argument("--out", default="environment.txt")
    args = parser.parse_args(argv)
    requirements = declared_requirements(ROOT / "pyproject.toml")
    by_version = {}
    for python in args.pythons:
        version = python_version(python)
        if version in by_version:
            raise SystemExit(f"lock: two interpreters are Python {version}; name one per version")
        by_version[version] = python
    versions = sorted(by_version, key=lambda v: tuple(map(int, v.split("."))))
    locks = {}
    with tempfile.TemporaryDirectory(prefix="cpnet-lock-ref-") as tmp:
        reference = Path(tmp) / f"reference-{versions[0]}.txt"
        for version in versions:
            start = time.monotonic()
            python = by_version[version]
            constraints = reference if locks else None
            pins = resolve(python, args.pip, requirements, constraints)
            how = f"constrained by Python {versions[0]}'s pins" if constraints else "newest versions"
            if pins is None:
                print(f"lock: Python {version} cannot use Python {versions[0]}'s pins; "
                      "resolving it unconstrained", flush=True)
                pins, how = resolve(python, args.pip, requirements), "unconstrained"
            if not locks:
                reference.write_text("\n".join(pins.values()) + "\n")
            locks[version] = pins
            print(f"lock: Python {version} ({python}, {how}): {len(pins)} pins in "
                  f"{time.monotonic() - start:.0f} s", flush=True)
    header = [
        "# Exact pins for cpnet_lab, written by `make lock` (do not edit by hand).",
        f"# Resolved in a clean virtualenv on each of Python {', '.join(sorted(locks))} from",
        "# pyproject.toml's dependencies and all its extras, then pip freeze (pip itself is pinned",
        "# in the Makefile).  A pin marked `; python_version == ...` holds for that Python only.",
        "# Install with: pip install -r environment.txt && pip install --no-deps --no-build-isolation -e .",
    ]
    out = ROOT / args.out
    out.write_text("\n".join(header + merge(locks)) + "\n")
    shared = sum(1 for line in merge(locks) if ";" not in line)
    print(f"lock: wrote {out.relative_to(ROOT)} ({shared} pins shared by all versions)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
