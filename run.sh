#!/usr/bin/env bash
# facerig set-up and entry points.
#   ./run.sh demo   set up .venv, then run the main job on the bundled defaults into out/
#   ./run.sh test   set up .venv (and .venv-blender, Blender for its tests), then run the tests
#   ./run.sh setup  set up .venv only
#   ./run.sh setup-blender  set up .venv and .venv-blender, for facerig blender --blend
set -euo pipefail
cd "$(dirname "$0")"

SYSTEM_PACKAGES=(libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libxrender1)

missing_system_packages() {
    command -v dpkg-query >/dev/null 2>&1 || return 0
    local pkg
    for pkg in "${SYSTEM_PACKAGES[@]}"; do
        dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || printf '%s ' "$pkg"
    done
}

apt_install() {
    local missing="$*"
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "facerig: installing system packages: $missing" >&2
        DEBIAN_FRONTEND=noninteractive apt-get update -qq
        # shellcheck disable=SC2086
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing >/dev/null
    else
        echo "facerig ERROR: setup: missing system packages: $missing" >&2
        echo "run: sudo apt-get install -y $missing" >&2
        exit 1
    fi
}

install_system_packages() {
    local missing
    missing="$(missing_system_packages)"
    [ -z "${missing// /}" ] || apt_install "$missing"
}

make_venv() {
    # Debian's python3 creates a venv only with python3-venv (ensurepip's wheels) installed
    python3 -m venv .venv >/dev/null 2>&1 && return 0
    rm -rf .venv
    apt_install python3-venv
    python3 -m venv .venv
}

setup_venv() {
    command -v python3 >/dev/null 2>&1 || { echo "facerig ERROR: setup: python3 not found; run: sudo apt-get install -y python3 python3-venv" >&2; exit 1; }
    [ -x .venv/bin/python ] || make_venv
    local stamp
    stamp="$(sha256sum pyproject.toml | cut -d' ' -f1)"
    if [ "$(cat .venv/.facerig-stamp 2>/dev/null)" != "$stamp" ] || ! .venv/bin/python -c 'import facerig' >/dev/null 2>&1; then
        .venv/bin/python -m pip install -q --upgrade pip
        .venv/bin/python -m pip install -q -e '.[test]'
        echo "$stamp" > .venv/.facerig-stamp
    fi
}

setup() {
    install_system_packages
    setup_venv
}

# The review page's tests open it in Debian's chromium; without it they skip.
install_test_browser() {
    [ -x /usr/bin/chromium ] && return 0
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        apt_install chromium
    else
        echo "facerig: no /usr/bin/chromium, the browser tests will skip (sudo apt-get install -y chromium)" >&2
    fi
}

# Blender as a Python module (bpy) for facerig blender --blend and the Blender tests, in a
# venv of its own: bpy pins numpy below 2. Where no wheel fits this platform and Python,
# the Blender tests skip.
BPY_VERSION=5.0.1

setup_blender_venv() {
    local stamp="bpy==$BPY_VERSION"
    [ "$(cat .venv-blender/.facerig-stamp 2>/dev/null)" = "$stamp" ] && return 0
    echo "facerig: installing Blender as a Python module (bpy $BPY_VERSION, about 375 MB) into .venv-blender (facerig blender --blend and its tests)" >&2
    rm -rf .venv-blender
    if python3 -m venv .venv-blender >/dev/null 2>&1 \
        && .venv-blender/bin/python -m pip install -q "bpy==$BPY_VERSION" "numpy<2" \
        && .venv-blender/bin/python -c 'import bpy' >/dev/null 2>&1; then
        echo "$stamp" > .venv-blender/.facerig-stamp
    else
        rm -rf .venv-blender
        echo "facerig: no bpy $BPY_VERSION for this platform and Python ($(python3 -V 2>&1)); the Blender tests will skip" >&2
    fi
}

case "${1:-demo}" in
    setup) setup ;;
    setup-blender) setup; setup_blender_venv ;;
    demo) setup; shift || true; .venv/bin/facerig demo -o out "$@" ;;
    test) setup; install_test_browser; setup_blender_venv; shift || true; .venv/bin/python -m pytest -q -n 2 "$@" ;;
    *) echo "usage: ./run.sh [demo|test|setup|setup-blender]" >&2; exit 2 ;;
esac
