#!/usr/bin/env bash
# Line coverage of raster_edu/ with the Numba kernels run as plain Python (NUMBA_DISABLE_JIT=1),
# so the lines inside kernels count too. Usage: bash tools/coverage_nojit.sh [pytest args...]
# The figure is recorded in docs/architecture.md ("Reliability").
set -euo pipefail
cd "$(dirname "$0")/.."
export NUMBA_DISABLE_JIT=1
python -m pytest -o addopts= -q -p no:cacheprovider \
    --cov=raster_edu --cov-report=term-missing:skip-covered --cov-fail-under=90 "$@"
