#!/usr/bin/env bash
# Line coverage of raster_edu/ with the Numba kernels run as plain Python (NUMBA_DISABLE_JIT=1),
# so the lines inside kernels count too. Usage: bash tools/coverage_nojit.sh [pytest args...]
# Needs the coverage extra: python -m pip install -e ".[dev,coverage]"
# The figure is recorded in docs/architecture.md ("Reliability").
set -euo pipefail
cd "$(dirname "$0")/.."
if ! python -c "import pytest_cov" 2>/dev/null; then
    echo 'coverage_nojit.sh: pytest-cov is not installed; run: python -m pip install -e ".[dev,coverage]"' >&2
    exit 2
fi
export NUMBA_DISABLE_JIT=1
python -m pytest -o addopts= -q -p no:cacheprovider \
    --cov=raster_edu --cov-report=term-missing:skip-covered --cov-fail-under=90 "$@"
