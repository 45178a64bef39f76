#!/usr/bin/env bash
# Creates (or reuses) the Python virtual environment the tests and benchmarks use:
#   cyclonedds  — the external DDS client of the integration tests
#   vqf, imufusion — reference orientation filters for side-by-side benchmarks
# Usage: cmake/python-venv.sh [VENV_DIR]   (default: build/venv). Idempotent.
set -euo pipefail
venv="${1:-build/venv}"
req=(cyclonedds==11.0.1 vqf imufusion numpy mcap==1.6.0 mcap-ros2-support==0.6.0 rerun-sdk==0.46.1)
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import cyclonedds, vqf, imufusion, numpy, mcap, mcap_ros2, rerun' 2>/dev/null; then
  "$venv/bin/pip" install -q --disable-pip-version-check "${req[@]}"
fi
echo "python-venv: $venv ready ($("$venv/bin/python" --version))"
