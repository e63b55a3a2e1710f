#!/usr/bin/env bash
# Browser tests of cpnet_lab (tests/browser): the notebooks in JupyterLab in a real Chromium.
# Installs Debian's chromium when it is missing (Playwright drives it through executable_path;
# no browser is downloaded), then runs `make browser-test` in the environment .ci/run set up.
set -euo pipefail
cd "$(dirname "$0")/.."
source .ci/chromium.sh
echo "Browser tests with $("$CHROMIUM" --version 2>/dev/null || echo "$CHROMIUM")"
make browser-test CHROMIUM="$CHROMIUM"
