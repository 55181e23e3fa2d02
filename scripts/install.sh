#!/usr/bin/env bash
# Install acdc_drake into ./.venv on Debian 12: system packages (when root),
# the virtual environment and the Python packages.  Idempotent: a stamp file
# records what was installed, so a second call returns at once.  Quiet: the
# tools' output goes to a log that is shown only when a step fails.
set -euo pipefail
cd "$(dirname "$0")/.."

SYSTEM_PACKAGES=(libegl1 libegl-mesa0 libgl1-mesa-dri libusb-1.0-0 libgomp1 ffmpeg)
VENV=.venv
STAMP="$VENV/.acdc-installed"
WANT="$(cat pyproject.toml scripts/install.sh | sha256sum | cut -c1-16)"

if [[ -f "$STAMP" && "$(cat "$STAMP")" == "$WANT" ]]; then
  exit 0
fi

LOG="$(mktemp -t acdc-install.XXXXXX)"
# Run "$@" with its output in $LOG; on failure print the log and stop.
quiet() {
  if ! "$@" >>"$LOG" 2>&1; then
    echo "error: install step failed: $*" >&2
    echo "------ install log ($LOG) ------" >&2
    tail -n 300 "$LOG" >&2
    exit 1
  fi
}
echo "[install] installing acdc_drake into $VENV (minutes the first time)" >&2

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
    quiet apt-get update
    quiet env DEBIAN_FRONTEND=noninteractive apt-get install -y "${missing[@]}"
  else
    echo "error: missing system packages: ${missing[*]}" >&2
    echo "       run: sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    exit 2
  fi
fi
if [[ -z "$PY" ]]; then PY=python3; fi

# --- virtual environment ------------------------------------------------------
if [[ ! -x "$VENV/bin/python" ]]; then
  quiet "$PY" -m venv "$VENV"
fi
quiet "$VENV/bin/python" -m pip install --upgrade pip
# torch first and pinned: the CPU build lies on these machines' disk, while a
# bare "torch" requirement would pull a multi-GB CUDA build.
quiet "$VENV/bin/python" -m pip install "torch==2.13.0"
quiet "$VENV/bin/python" -m pip install -e ".[test]"
echo "$WANT" > "$STAMP"
rm -f "$LOG"
echo "[install] done: $VENV" >&2
