#!/usr/bin/python3
"""Issue 20, item 5 (feel_scenarios.test): the feel_autopilot scenario of scripts/sim.sh, both yokes, lockstep.
The autopilot (feel_player) engages at 1 s; the pilot of each yoke pushes 4.5 N.m from 9 s to 10.5 s, above
transport_pitch's override force for longer than its override time; disengaged at 12 s, engaged again at 13 s."""
import threading
import time
import unittest

import rospy
from active_yoke.msg import FeelState, YokeState

YOKES = ['pilot', 'copilot']


class FeelScenarios(unittest.TestCase):
    def test_both_yokes_fly_the_autopilot_scenario(self):
        lock = threading.Lock()
        states = {y: [] for y in YOKES}
        theta = {y: {} for y in YOKES}

        def on_feel(y):
            def cb(m):
                with lock:
                    states[y].append((m.header.stamp.to_sec(), m))
            return cb

        def on_hw(y):
            def cb(m):
                if m.cycle % 100 == 0:
                    with lock:
                        theta[y][m.cycle] = m.theta_y
            return cb

        subs = [rospy.Subscriber('/%s/controller/feel_state' % y, FeelState, on_feel(y), queue_size=1000) for y in YOKES]
        subs += [rospy.Subscriber('/%s/hw/state' % y, YokeState, on_hw(y), queue_size=2000) for y in YOKES]
        end = time.time() + 360.0
        while time.time() < end:
            with lock:
                if all(s and s[-1][0] >= 16.0 for s in states.values()):
                    break
            time.sleep(0.2)
        with lock:
            got = {y: list(states[y]) for y in YOKES}
            th = {y: dict(theta[y]) for y in YOKES}
        for y in YOKES:
            self.assertTrue(got[y] and got[y][-1][0] >= 16.0, '%s: FeelState did not reach 16 s' % y)

            def at(t):
                best = None
                for stamp, m in got[y]:
                    if stamp <= t + 1e-9:
                        best = m
                return best

            self.assertEqual(at(4.9).profile, 'transport_pitch', y)
            self.assertEqual(at(4.9).autopilot, 'engaged', y)
            self.assertAlmostEqual(at(4.9).neutral, 0.1, delta=2e-3, msg=y)
            self.assertAlmostEqual(th[y][4900], 0.1, delta=0.02, msg='%s: not back-driven to 0.1 rad' % y)
            self.assertEqual(at(8.9).autopilot, 'engaged', y)
            self.assertAlmostEqual(th[y][8900], -0.05, delta=0.02, msg='%s: not back-driven to -0.05 rad' % y)
            first = next((s for s, m in got[y] if s > 9.0 and m.autopilot == 'overridden'), None)
            self.assertIsNotNone(first, '%s: the push did not override the autopilot' % y)
            self.assertGreater(first, 9.0 + 0.4 - 1e-9, y)
            self.assertLess(first, 10.5, y)
            self.assertEqual(at(11.9).autopilot, 'overridden', '%s: latched while engaged' % y)
            self.assertEqual(at(12.9).autopilot, 'off', y)
            self.assertEqual(at(15.9).autopilot, 'engaged', y)
            self.assertAlmostEqual(at(15.9).neutral, 0.0, delta=2e-3, msg=y)
            self.assertFalse(at(15.9).flight_stale, y)
            print('%s: overridden at %.3f s' % (y, first))


if __name__ == '__main__':
    import rostest
    rospy.init_node('feel_scenarios_test')
    rostest.rosrun('active_yoke', 'feel_scenarios', FeelScenarios)
