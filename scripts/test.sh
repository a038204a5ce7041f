#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test (gtest unit tests of the core,
# rostests against the mock hardware, launch-file checks), then the install space (make install into a temporary
# prefix, sim.launch from there at 1 kHz on both yokes, a downstream package on the core) and catkin_lint
# (test/install/install_check.py), and exits non-zero when any test fails.
set -eo pipefail
source "$(dirname "$0")/lib/common.sh"

ay_install_deps
ay_web_deps  # before the build: the install space takes web/dist
ay_build
ay_devel_env
rm -rf "$AY_BUILD/test_results"
# The fault campaign's rows (docs/safety.md, "Fault campaign"): each campaign test writes its rows here.
export AY_FAULT_CAMPAIGN_DIR="$AY_BUILD/test_results/fault_campaign"
ay_log "running the tests (results in $AY_BUILD/test_results)"
# run_tests never fails by itself on a failing test; catkin_test_results gives the verdict.
make -C "$AY_BUILD" -j1 --no-print-directory run_tests >"$AY_BUILD/run_tests.log" 2>&1 || {
  tail -50 "$AY_BUILD/run_tests.log" >&2; ay_die "run_tests could not run (log: $AY_BUILD/run_tests.log)"; }
grep -E '^\[ *(RUN|OK|FAILED|PASSED) *\]|^\[ROSTEST\]|^(SUMMARY|RESULT|FAILURE|ERROR)' "$AY_BUILD/run_tests.log" \
  | grep -vE '^\[ *(RUN|OK) *\]' || true
ay_log "the control-feel report of every shipped profile (issue 20; $AY_BUILD/feel_report)"
# A test case per profile in test_results/active_yoke/feel_report.xml, counted below with the others.
FEEL_REPORT_JUNIT="$AY_BUILD/test_results/active_yoke/feel_report.xml" \
  "$AY_ROOT/scripts/feel_report.sh" "$AY_BUILD/feel_report" || true
ay_log "checking the install space and catkin_lint (logs in $AY_BUILD/install_check)"
# Its verdicts are test cases of test_results/active_yoke/install_check.xml, counted below with the others.
python3 "$AY_ROOT/test/install/install_check.py" --build "$AY_BUILD" --results "$AY_BUILD/test_results" || true
catkin_test_results --verbose "$AY_BUILD/test_results" | tail -n 30 && status=0 || status=$?
# Every campaign row within its bound, the deterministic ones as in the committed table.
python3 "$AY_ROOT/scripts/fault_campaign.py" check --dir "$AY_FAULT_CAMPAIGN_DIR" || status=1
# One closing line in the plain "N passed, N failed" form that CI reads.
python3 "$AY_ROOT/scripts/lib/count_results.py" "$AY_BUILD/test_results"
exit $status
