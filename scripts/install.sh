#!/usr/bin/env bash
# Install acdc_drake into ./.venv on Debian 12: system packages (when root),
# the virtual environment and the Python packages.  Idempotent: a stamp file
# records what was installed, so a second call returns at once.
set -euo pipefail
cd "$(dirname "$0")/.."

SYSTEM_PACKAGES=(libegl1 libegl-mesa0 libgl1-mesa-dri libusb-1.0-0 libgomp1 ffmpeg)
VENV=.venv
STAMP="$VENV/.acdc-installed"
WANT="$(cat pyproject.toml scripts/install.sh | sha256sum | cut -c1-16)"

if [[ -f "$STAMP" && "$(cat "$STAMP")" == "$WANT" ]]; then
  exit 0
fi

# --- system packages -------------------------------------------------------
missing=()
for pkg in "${SYSTEM_PACKAGES[@]}"; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
PY=""
for cand in python3.11 python3.12 python3; do
  if command -v "$cand" >/dev/null 2>&1; then
    ver="$("$cand" -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')"
    if [[ "$ver" == "3.11" || "$ver" == "3.12" ]]; then PY="$cand"; break; fi
  fi
done
if [[ -z "$PY" ]]; then
  missing+=(python3 python3-venv)
elif ! "$PY" -c 'import venv, ensurepip' >/dev/null 2>&1; then
  missing+=(python3-venv)
fi
if (( ${#missing[@]} )); then
  if [[ "$(id -u)" == 0 ]]; then
    echo "[install] apt-get install ${missing[*]}" >&2
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
  else
    echo "error: missing system packages: ${missing[*]}" >&2
    echo "       run: sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    exit 2
  fi
fi
if [[ -z "$PY" ]]; then PY=python3; fi

# --- virtual environment ------------------------------------------------------
if [[ ! -x "$VENV/bin/python" ]]; then
  echo "[install] creating $VENV with $PY" >&2
  "$PY" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install -q --upgrade pip
# torch first and pinned: the CPU build lies on these machines' disk, while a
# bare "torch" requirement would pull a multi-GB CUDA build.
"$VENV/bin/python" -m pip install -q "torch==2.13.0"
"$VENV/bin/python" -m pip install -q -e ".[test]"
echo "$WANT" > "$STAMP"
echo "[install] done: $VENV" >&2
