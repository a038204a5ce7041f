#!/usr/bin/env bash
# The control-feel report of every shipped profile (config/profiles/*.yaml) on the simulated yoke: one JSON and
# three PNG figures per profile in OUT_DIR (default build/feel_report); exits non-zero when a profile fails.
#   scripts/feel_report.sh [OUT_DIR] [extra yoke_feel_test options, e.g. --torque-sensor-gain 1.3]
# FEEL_REPORT_JUNIT=FILE also writes the verdicts as JUnit XML, a test case per profile (scripts/test.sh puts it
# in the test results, so that a failing profile fails the README's test command), and a test case per yoke of
# the suite's feel tests (the rostests feel_test_rigid, feel_test_spring, feel_test_wrong_bench; FEEL_SUITE_DIRS: their OUT
# directories) with the reports copied to OUT_DIR/suite/.
set -eo pipefail
# Installed (rosrun active_yoke feel_report.sh): the tool and the plot script beside it, the profiles in the share
# space, the report in ./feel_report.
here="$(cd "$(dirname "$0")" && pwd)"
if [ -f "$here/lib/common.sh" ]; then
  root="$(cd "$here/.." && pwd)"
  tool="$root/build/devel/lib/active_yoke/yoke_feel_test"
  plot="$root/scripts/plot_feel_test.py"
  default_out="$root/build/feel_report"
else
  root="$(rospack find active_yoke)" || { echo "feel_report: active_yoke not on the package path" >&2; exit 2; }
  tool="$here/yoke_feel_test"
  plot="$here/plot_feel_test.py"
  default_out="$PWD/feel_report"
fi
out="${1:-$default_out}"
shift || true
[ -x "$tool" ] || { echo "feel_report: build yoke_feel_test first (make -C build yoke_feel_test)" >&2; exit 2; }
mkdir -p "$out"
status=0
cases=()
for f in "$root"/config/profiles/*.yaml; do
  name="$(basename "$f" .yaml)"
  start=$(date +%s.%N)
  rc=0
  "$tool" --profile "$f" --json "$out/$name.json" "$@" > "$out/$name.txt" 2>&1 || rc=$?
  [ "$rc" = 0 ] || status=1
  [ -f "$out/$name.json" ] && /usr/bin/python3 "$plot" "$out/$name.json" -o "$out/$name" > /dev/null
  echo "$name: $(tail -1 "$out/$name.txt" | sed 's/.*: //')  ($out/$name.json, ${name}_{sweep,release,table}.png)"
  cases+=("$name" "$rc" "$start" "$(date +%s.%N)" "$out/$name.txt")
done
# The feel test through the suite (both yokes, the coupling independent, rigid and spring, a wrong bench): the
# rostests feel_test_rigid, feel_test_spring and feel_test_wrong_bench (run before this by scripts/test.sh) leave OUT/verdict.json (each
# yoke's expectation and whether its report met it) and the reports; they are copied to OUT_DIR/suite/<test>/ and
# become test cases "suite.<test>.<yoke>" (skipped when the rostest did not run).
suite_dirs="${FEEL_SUITE_DIRS:-/tmp/active_yoke_feel_test_rigid /tmp/active_yoke_feel_test_spring /tmp/active_yoke_feel_test_wrong_bench}"
suite=()
for d in $suite_dirs; do
  test_name="$(basename "$d" | sed 's/^active_yoke_//')"
  if [ -f "$d/verdict.json" ]; then
    mkdir -p "$out/suite/$test_name"
    cp "$d"/*.json "$d"/*.png "$out/suite/$test_name/" 2>/dev/null || true
    echo "suite $test_name: $(/usr/bin/python3 -c 'import json,sys; v=json.load(open(sys.argv[1])); print(", ".join("%s %s (expected %s)" % (y, "met" if r["met"] else "NOT MET", r["expect"]) for y, r in v["yokes"].items()))' "$d/verdict.json")  ($out/suite/$test_name/)"
    /usr/bin/python3 -c 'import json,sys; v=json.load(open(sys.argv[1])); sys.exit(0 if v["yokes"] and all(r["met"] for r in v["yokes"].values()) else 1)' "$d/verdict.json" || status=1
  else
    echo "suite $test_name: not run ($d/verdict.json missing: rostest active_yoke $test_name.test writes it)"
  fi
  suite+=("$test_name" "$d/verdict.json")
done
if [ -n "${FEEL_REPORT_JUNIT:-}" ]; then
  mkdir -p "$(dirname "$FEEL_REPORT_JUNIT")"
  /usr/bin/python3 - "$FEEL_REPORT_JUNIT" "${#cases[@]}" "${cases[@]}" "${suite[@]}" <<'PY'
import json
import os
import sys
from xml.sax.saxutils import escape, quoteattr
out, n, rest = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
cases = [rest[i:i + 5] for i in range(0, n, 5)]
suite = [rest[i:i + 2] for i in range(n, len(rest), 2)]
body, failures, skipped = [], 0, 0
for name, rc, start, end, txt in cases:
    body.append('  <testcase classname="feel_report" name=%s time="%.3f">' % (quoteattr(name), float(end) - float(start)))
    if rc != '0':
        failures += 1
        text = open(txt, errors='replace').read()[-4000:]
        body.append('    <failure message=%s>%s</failure>' % (quoteattr('yoke_feel_test exit %s' % rc), escape(text)))
    body.append('  </testcase>')
for test, path in suite:
    if not os.path.exists(path):
        skipped += 1
        body.append('  <testcase classname="feel_report.suite" name=%s time="0">' % quoteattr(test))
        body.append('    <skipped message=%s/>' % quoteattr('not run: rostest active_yoke %s.test writes %s' % (test, path)))
        body.append('  </testcase>')
        continue
    v = json.load(open(path))
    for yoke, r in v['yokes'].items():
        body.append('  <testcase classname="feel_report.suite" name=%s time="0">' % quoteattr('%s.%s' % (test, yoke)))
        if not r['met']:
            failures += 1
            body.append('    <failure message=%s/>' % quoteattr('%s: expected %s, not met (%s)' % (yoke, r['expect'], r['json'])))
        body.append('  </testcase>')
lines = ['<?xml version="1.0" encoding="utf-8"?>',
         '<testsuite name="feel_report" tests="%d" failures="%d" errors="0" skipped="%d">'
         % (sum(1 for b in body if b.startswith('  <testcase')), failures, skipped)] + body + ['</testsuite>']
open(out, 'w').write('\n'.join(lines) + '\n')
PY
fi
exit $status
