#!/usr/bin/env bash
# Browser tests of cpnet_lab (tests/browser): the notebooks in JupyterLab in a real Chromium.
# Installs Debian's chromium when it is missing (Playwright drives it through executable_path;
# no browser is downloaded), then runs `make browser-test` in the environment .ci/run set up.
set -euo pipefail
cd "$(dirname "$0")/.."
CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$CHROMIUM" ]; then
    echo "Chromium missing at $CHROMIUM: installing Debian's chromium"
    if [ "$(id -u)" -eq 0 ]; then SUDO=; else SUDO=sudo; fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium
    CHROMIUM=/usr/bin/chromium
fi
echo "Browser tests with $("$CHROMIUM" --version 2>/dev/null || echo "$CHROMIUM")"
make browser-test CHROMIUM="$CHROMIUM"
