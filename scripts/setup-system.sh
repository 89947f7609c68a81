#!/bin/sh
# Checks what glshade needs from the operating system and installs it with apt where it can:
# a Python >= 3.10 that can create virtual environments, Mesa's EGL + llvmpipe, and Debian's
# chromium (the browser tests of `glshade view` drive it with Playwright; no browser download).
# Usage: scripts/setup-system.sh PYTHON [core]   (core: what rendering needs, no browser)
set -eu
PYTHON=${1:-python3}
MODE=${2:-all}
EGL_PACKAGES="libegl1 libegl-mesa0 libgl1-mesa-dri"
# libgles2: ANGLE's gl-egl path runs WebGL2 on Mesa's GLES; fonts: the page's text
BROWSER_PACKAGES="chromium libgles2 fonts-liberation"

can_apt() { [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; }

apt_install() {
    echo "glshade: installing $* with apt-get" >&2
    DEBIAN_FRONTEND=noninteractive apt-get update -qq >/dev/null
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$@" >/dev/null
}

need() {  # need WHAT PACKAGES...
    what=$1; shift
    if can_apt; then apt_install "$@"; return; fi
    echo "glshade: $what is missing. Install it with:" >&2
    echo "    sudo apt-get install $*" >&2
    exit 1
}

if ! command -v "$PYTHON" >/dev/null 2>&1; then
    need "Python 3 ($PYTHON)" python3 python3-venv
fi
if ! "$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 10))'; then
    echo "glshade: $PYTHON is $("$PYTHON" --version 2>&1); glshade needs Python >= 3.10." >&2
    echo "    Run: make PYTHON=python3.11 ...   (or any Python >= 3.10)" >&2
    exit 1
fi
if ! "$PYTHON" -c 'import venv, ensurepip' >/dev/null 2>&1; then
    ver=$("$PYTHON" -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')
    need "Python's venv module" "python$ver-venv"
fi

installed() {  # installed PACKAGES...: all of them are installed (dpkg)
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || return 1
    done
}

egl_present() {
    if command -v dpkg-query >/dev/null 2>&1; then
        installed $EGL_PACKAGES
        return
    fi
    ldconfig -p 2>/dev/null | grep -q 'libEGL.so.1' && ldconfig -p | grep -q 'libEGL_mesa'
}
if ! egl_present; then
    need "Mesa's EGL and software rasteriser (llvmpipe)" $EGL_PACKAGES
fi

browser_present() {
    if command -v dpkg-query >/dev/null 2>&1; then
        installed $BROWSER_PACKAGES
        return
    fi
    command -v chromium >/dev/null 2>&1
}
if [ "$MODE" != core ] && ! browser_present; then
    need "Chromium (the browser tests of glshade view)" $BROWSER_PACKAGES
fi
