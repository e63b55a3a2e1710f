# Sourced by the CI scripts that drive a browser: sets CHROMIUM, installing Debian's chromium when
# it is missing (Playwright drives it through executable_path; no browser is downloaded).
CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$CHROMIUM" ]; then
    echo "Chromium missing at $CHROMIUM: installing Debian's chromium"
    if [ "$(id -u)" -eq 0 ]; then SUDO=; else SUDO=sudo; fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium
    CHROMIUM=/usr/bin/chromium
fi
