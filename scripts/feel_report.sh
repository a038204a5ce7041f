#!/usr/bin/env bash
# The control-feel report of every shipped profile (config/profiles/*.yaml) on the simulated yoke: one JSON and
# three PNG figures per profile in OUT_DIR (default build/feel_report); exits non-zero when a profile fails.
#   scripts/feel_report.sh [OUT_DIR] [extra yoke_feel_test options, e.g. --torque-sensor-gain 1.3]
# FEEL_REPORT_JUNIT=FILE also writes the verdicts as JUnit XML, a test case per profile (scripts/test.sh puts it
# in the test results, so that a failing profile fails the README's test command).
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
if [ -n "${FEEL_REPORT_JUNIT:-}" ]; then
  mkdir -p "$(dirname "$FEEL_REPORT_JUNIT")"
  /usr/bin/python3 - "$FEEL_REPORT_JUNIT" "${cases[@]}" <<'PY'
import sys
from xml.sax.saxutils import escape, quoteattr
out, rest = sys.argv[1], sys.argv[2:]
cases = [rest[i:i + 5] for i in range(0, len(rest), 5)]
failures = sum(1 for c in cases if c[1] != '0')
lines = ['<?xml version="1.0" encoding="utf-8"?>',
         '<testsuite name="feel_report" tests="%d" failures="%d" errors="0">' % (len(cases), failures)]
for name, rc, start, end, txt in cases:
    lines.append('  <testcase classname="feel_report" name=%s time="%.3f">' % (quoteattr(name), float(end) - float(start)))
    if rc != '0':
        text = open(txt, errors='replace').read()[-4000:]
        lines.append('    <failure message=%s>%s</failure>' % (quoteattr('yoke_feel_test exit %s' % rc), escape(text)))
    lines.append('  </testcase>')
lines.append('</testsuite>')
open(out, 'w').write('\n'.join(lines) + '\n')
PY
fi
exit $status
