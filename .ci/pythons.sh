#!/usr/bin/env bash
# The other supported Pythons: for each supported version other than the one `make` picks by
# default, if this machine has it, a fresh virtualenv from environment.txt, the unit tests
# (`make unit`: the tests not marked slow; the default interpreter also runs `make test-full`) and one notebook
# under nbmake.  A supported version the
# machine lacks is reported and skipped; any failure on a version it has stops CI (exit 1).
set -euo pipefail
cd "$(dirname "$0")/.."
NOTEBOOK="${CI_PYTHONS_NOTEBOOK:-notebooks/01_arm_model_and_dh.ipynb}"
read -r default _ < <(make -s which-python)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
ran=() skipped=()
for version in $(make -s supported-pythons); do
    [ "$version" = "$default" ] && continue
    if ! found="$(make -s which-python PYTHON="python$version" 2>/dev/null)"; then
        echo "== Python $version: not on this machine, skipped"
        skipped+=("$version")
        continue
    fi
    echo "== Python $version (${found#* }): fresh venv, unit tests, $NOTEBOOK under nbmake"
    start=$SECONDS
    venv="$work/venv-$version"
    if ! make venv PYTHON="python$version" VENV="$venv" \
        || ! make unit PYTHON="python$version" VENV="$venv" \
        || ! make notebooks PYTHON="python$version" VENV="$venv" NOTEBOOKS="$NOTEBOOK"; then
        echo "FAILED on Python $version: see the output above." >&2
        exit 1
    fi
    echo "== Python $version passed in $((SECONDS - start)) s"
    rm -rf "$venv"
    ran+=("$version")
done
echo "Other Pythons: passed on ${ran[*]:-none}${skipped:+; skipped (not installed) ${skipped[*]}}."
