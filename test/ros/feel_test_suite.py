#!/usr/bin/python3
"""Issue 20 (feel_test_rigid.test, feel_test_wrong_bench.test): the feel test flown on the suite (launch/feel_test.launch,
lockstep, both yokes) and analysed from the recording by yoke_feel_test --recording. Params: ~out (the launch's out
directory), ~expect: pass (the yoke passes every test) | compensation_off (the yoke fails its free-release
periods, P0 long: the felt inertia Ja + Jy), for every yoke or as a mapping yoke -> expectation,
~reference_inertia [kg.m^2] (the reports' reference Ja), ~tests (the test names every report must hold),
~yokes (the yokes analysed, default both; another is only checked to be recorded and not analysed: the spring
coupling's copilot), ~independent_reference (optional, [[test name, reference, tolerance], ...] of the single yoke's
report: the report's reference must differ from it by more than the tolerance, and so must the measurement: the
coupling is felt and its reference used, feel_test_spring.test).
Writes OUT/verdict.json (each yoke's expectation and whether its report met it), which scripts/feel_report.sh
puts in the CI's feel report."""
import json
import os
import time
import unittest

import rospy

YOKES = ['pilot', 'copilot']


class FeelTestSuite(unittest.TestCase):
    def test_the_recorded_yokes_get_the_feel_report(self):
        out = rospy.get_param('~out')
        expect = rospy.get_param('~expect')
        names = rospy.get_param('~tests')
        ref_ja = float(rospy.get_param('~reference_inertia'))
        yokes = rospy.get_param('~yokes', YOKES)
        independent = rospy.get_param('~independent_reference', [])
        expects = expect if isinstance(expect, dict) else {y: expect for y in yokes}
        verdict = {'test': rospy.get_param('~test_name', os.path.basename(out.rstrip('/'))), 'out': out, 'yokes': {}}
        verdict_path = os.path.join(out, 'verdict.json')
        if os.path.exists(verdict_path):
            os.remove(verdict_path)
        summary = os.path.join(out, 'summary.json')
        end = time.time() + 540.0
        while time.time() < end and not os.path.exists(summary):
            time.sleep(0.5)
        self.assertTrue(os.path.exists(summary), 'no %s: the session did not end' % summary)
        with open(summary) as f:
            s = json.load(f)
        for y in YOKES:
            if y not in yokes:
                self.assertFalse(s['yokes'][y].get('analysed', True), '%s: analysed, not expected to be' % y)
                self.assertGreaterEqual(s['yokes'][y]['samples'], int(1000 * (s['end'] - s['yokes'][y]['first'])) - 2,
                                        '%s: cycles lost' % y)
                continue
            expect = expects[y]
            verdict['yokes'][y] = {'expect': expect, 'met': False, 'json': s['yokes'][y]['json']}
            with open(verdict_path, 'w') as f:
                json.dump(verdict, f, indent=1)
            with open(s['yokes'][y]['json']) as f:
                r = json.load(f)
            tests = {t['name']: t for t in r['tests']}
            print('%s: %s' % (y, ', '.join('%s %.4g/%.4g %s' % (n, t['measured'] if t['measured'] is not None else float('nan'),
                                                                 t['reference'], 'PASS' if t['pass'] else 'FAIL')
                                            for n, t in tests.items())))
            self.assertEqual(r['source'], 'recording', y)
            self.assertAlmostEqual(r['reference_inertia'], ref_ja, places=9, msg=y)
            # Every cycle from the plan's 2 s lead on (a cycle before it may be lost on a loaded machine, see
            # feel_test_recorder.py; a gap later would fail the analysis: exit 2).
            self.assertLessEqual(s['yokes'][y]['first'], 1.0, '%s: the recording starts late' % y)
            self.assertGreaterEqual(s['yokes'][y]['samples'], int(1000 * (s['end'] - s['yokes'][y]['first'])) - 2,
                                    '%s: cycles lost' % y)
            for n in names:
                self.assertIn(n, tests, '%s: %s missing' % (y, n))
            for n, ref, tol in independent:
                t = tests[n]
                self.assertGreater(abs(t['reference'] - ref), tol,
                                   '%s: %s reference %.4g is the single yoke\'s (%.4g +- %.4g)' % (y, n, t['reference'], ref, tol))
                self.assertGreater(abs(t['measured'] - ref), tol,
                                   '%s: %s measured %.4g would pass the single yoke\'s reference too (%.4g +- %.4g)'
                                   % (y, n, t['measured'], ref, tol))
            if expect == 'pass':
                self.assertTrue(r['pass'], '%s: %s' % (y, [n for n, t in tests.items() if not t['pass']]))
                self.assertEqual(s['yokes'][y]['exit'], 0, y)
            else:
                self.assertFalse(r['pass'], y)
                self.assertEqual(s['yokes'][y]['exit'], 1, y)
                p0 = tests['dynamic_positive.P0']
                self.assertFalse(p0['pass'], y)
                self.assertGreater(p0['measured'], p0['reference'], '%s: the heavier felt inertia lengthens P0' % y)
            verdict['yokes'][y]['met'] = True
            verdict['yokes'][y]['failed_tests'] = [n for n, t in tests.items() if not t['pass']]
            with open(verdict_path, 'w') as f:
                json.dump(verdict, f, indent=1)


if __name__ == '__main__':
    import rostest
    rospy.init_node('feel_test_suite')
    rostest.rosrun('active_yoke', 'feel_test_suite', FeelTestSuite)
