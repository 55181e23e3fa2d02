#!/usr/bin/env bash
# The project's single entry point.
#   bash dev.sh run [acdc run flags]   install if needed, run the default scenario
#   bash dev.sh test [pytest flags]    install if needed, run the test suite
#   bash dev.sh slow                   install if needed, run the slow end-to-end tests
set -euo pipefail
cd "$(dirname "$0")"
cmd="${1:-}"; shift || true
case "$cmd" in
  run)
    bash scripts/install.sh
    exec .venv/bin/python -m acdc_drake run "$@" ;;
  test)
    bash scripts/install.sh
    exec .venv/bin/python -m pytest -q "$@" ;;
  slow)
    bash scripts/install.sh
    exec .venv/bin/python -m pytest -q -m slow "$@" ;;
  *)
    echo "usage: bash dev.sh {run|test|slow} [args]" >&2; exit 2 ;;
esac
