#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test (gtest unit tests of the core,
# rostests against the mock hardware, launch-file checks) and exits non-zero when any test fails.
set -eo pipefail
source "$(dirname "$0")/lib/common.sh"

ay_install_deps
ay_build
ay_devel_env
rm -rf "$AY_BUILD/test_results"
ay_log "running the tests (results in $AY_BUILD/test_results)"
# run_tests never fails by itself on a failing test; catkin_test_results gives the verdict.
make -C "$AY_BUILD" -j1 --no-print-directory run_tests >"$AY_BUILD/run_tests.log" 2>&1 || {
  tail -50 "$AY_BUILD/run_tests.log" >&2; ay_die "run_tests could not run (log: $AY_BUILD/run_tests.log)"; }
grep -E '^\[ *(RUN|OK|FAILED|PASSED) *\]|^\[ROSTEST\]|^(SUMMARY|RESULT|FAILURE|ERROR)' "$AY_BUILD/run_tests.log" \
  | grep -vE '^\[ *(RUN|OK) *\]' || true
catkin_test_results --verbose "$AY_BUILD/test_results" | tail -n 30 && status=0 || status=$?
# One closing line in the plain "N passed, N failed" form that CI reads.
python3 "$AY_ROOT/scripts/lib/count_results.py" "$AY_BUILD/test_results"
exit $status
