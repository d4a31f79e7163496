#!/usr/bin/env bash
# The full fault test of issue 6, run by hand (minutes, not CI): the 60,000-sample thesis campaign
# (cases/uniform_2d_square_mc.yaml) killed with SIGKILL five times at random moments and resumed.
#   tests/faults/kill_resume_full.sh [BUILD_DIR] [SEED]        (BUILD_DIR default: build)
set -eu
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$ROOT/build}
exec "$ROOT/tests/faults/kill_resume.sh" "$BUILD/tools/icetraj-batch" "$ROOT/cases/uniform_2d_square_mc.yaml" \
  "$BUILD/faults/full" 0 5 ${2:-}
