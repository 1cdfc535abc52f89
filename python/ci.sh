#!/usr/bin/env bash
# The Python package's tests: build the wheel into a fresh virtual environment and run pytest
# (with Ray, for the distributed sweep). Called by .ci/run after the README's test command;
# it needs the release and test builds those made (the tests compare with the command line).
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${KINETOSTAT_VENV:-target/python-venv}
start=$(date +%s)
python3 -m venv --clear "$VENV"
"$VENV/bin/python" -m pip install --quiet --upgrade pip
"$VENV/bin/python" -m pip install --quiet numpy pandas pytest "ray>=2.9"
echo "python/ci.sh: environment ready in $(( $(date +%s) - start )) s"
build=$(date +%s)
"$VENV/bin/python" -m pip install --quiet ./python
echo "python/ci.sh: package built and installed in $(( $(date +%s) - build )) s"
tests=$(date +%s)
"$VENV/bin/python" -m pytest -q python/tests
echo "python/ci.sh: pytest in $(( $(date +%s) - tests )) s; all in $(( $(date +%s) - start )) s"
