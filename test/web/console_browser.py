#!/usr/bin/python3
"""Issue 21: the operator console in a real browser and the protocol as Lichtblick / Foxglove see it, against
sim.launch in lockstep with the bridge (console_browser.test).

test_1_*: console_browser.mjs drives Debian's chromium headless (playwright-core, the system browser) through the
console: plots of both yokes, the pilot's injected peak-current trip shown with its cause and time, reset and enable
behind confirmations, Ja 0.5 in force, Ja 0.01 refused with the controller's text, the read-only page of a bridge
bound to 0.0.0.0 refused a control. Then every effect is read back over ROS here.
test_2_*: protocol_hw_state.mjs (@foxglove/ws-protocol, @foxglove/rosmsg-serialization) decodes /pilot/hw/state
against the advertised definition; each decoded message equals, field by field, the ROS message of the same cycle.

Needs node >= 18 and web/node_modules (`npm ci` in web/, scripts/test.sh does it) and /usr/bin/chromium."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospkg
import rospy
import rostest
from dynamic_reconfigure.msg import Config

from active_yoke.msg import ControllerState, SafetyState, YokeState

PKG = 'active_yoke'
ROOT = rospkg.RosPack().get_path(PKG)
WEB = os.path.join(ROOT, 'web')
NODE_TIMEOUT = 200.0  # [s] wall bound of the browser run (its own steps wait at most 60 s each)
CHROMIUM = os.environ.get('AY_CHROMIUM', '/usr/bin/chromium')
YOKE_FIELDS = ['cycle', 'run_id', 'theta_y', 'theta_m', 'omega_y', 'omega_m', 'torque_measured', 'torque_applied',
               'motor_current', 'drive_state', 'fault_bits', 'verdict_cycle', 'trip_latency_cycles', 'command_holder']


def bound_port(node):
    deadline = time.time() + 60.0
    while time.time() < deadline and not rospy.is_shutdown():
        port = rospy.get_param(node + '/bound_port', 0)
        if port:
            return port
        time.sleep(0.1)
    raise AssertionError(node + '/bound_port was not set within 60 s (did the bridge start?)')


def too_old_node():
    """Ubuntu focal's node 10 cannot run the npm packages (they need 18): the tests are skipped there, saying so."""
    node = shutil.which('node')
    if not node:
        return ''
    version = subprocess.run([node, '--version'], capture_output=True, text=True).stdout.strip()
    if int(version.lstrip('v').split('.')[0]) < 18:
        return 'node %s is older than 18 (playwright-core and @foxglove/ws-protocol need 18)' % version
    return ''


def missing_tools():
    """What the browser tests need and is not there, named with its remedy (empty when all is there)."""
    if not shutil.which('node'):
        return 'node not found (apt: nodejs; scripts/lib/common.sh installs it)'
    for package in ['playwright-core', '@foxglove/ws-protocol', 'ws']:
        if not os.path.isdir(os.path.join(WEB, 'node_modules', package)):
            return '%s missing in %s/node_modules: run `npm ci` in %s' % (package, WEB, WEB)
    if not os.path.isfile(os.path.join(WEB, 'dist', 'console.js')):
        return 'web/dist/console.js missing: run `npm ci` (or `npm run build`) in %s' % WEB
    if not os.access(CHROMIUM, os.X_OK):
        return '%s not found (apt: chromium)' % CHROMIUM
    return ''


def latest(topic, cls, predicate=lambda m: True, timeout=30.0):
    """The first message on `topic` satisfying `predicate` within `timeout` [s wall] (None when none)."""
    got = []
    event = threading.Event()

    def on(m):
        if not event.is_set() and predicate(m):
            got.append(m)
            event.set()

    sub = rospy.Subscriber(topic, cls, on, queue_size=10)
    event.wait(timeout)
    sub.unregister()
    return got[0] if got else None


class ConsoleBrowser(unittest.TestCase):
    checks = []
    run_log = ''

    @classmethod
    def setUpClass(cls):
        rospy.init_node('console_browser_test', anonymous=True)
        cls.skip = too_old_node()
        cls.missing = '' if cls.skip else missing_tools()
        if cls.skip or cls.missing:
            return
        cls.port = bound_port('/bridge')
        cls.open_port = bound_port('/open/bridge')
        cls.tmp = tempfile.mkdtemp(prefix='console_browser_')
        results = os.path.join(cls.tmp, 'checks.json')
        # The screenshot (docs/figures/console.png) only when asked: it checks nothing and a full page takes seconds.
        screenshot = os.environ.get('AY_CONSOLE_SCREENSHOT', '')
        started = time.time()
        browser = subprocess.Popen(
            ['node', os.path.join(ROOT, 'test', 'web', 'console_browser.mjs'),
             '--url', 'http://127.0.0.1:%d/' % cls.port, '--open-url', 'http://127.0.0.1:%d/' % cls.open_port,
             '--results', results, '--chromium', CHROMIUM] + (['--screenshot', screenshot] if screenshot else []),
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        # The protocol client runs while the browser does (test_2 checks what it got): once the clock runs, so that
        # its messages are of different cycles (the clock holds cycle 0 until the page has subscribed).
        cls.protocol = cls.run_protocol_client()
        try:
            out, _ = browser.communicate(timeout=NODE_TIMEOUT)
        except subprocess.TimeoutExpired:
            browser.kill()
            out, _ = browser.communicate()
        cls.browser_seconds = time.time() - started
        cls.run_log = out
        if os.path.isfile(results):
            with open(results) as f:
                cls.checks = json.load(f)
        sys.stderr.write('console_browser.mjs: %.1f s, exit %d, screenshot %s\n%s\n' %
                         (cls.browser_seconds, browser.returncode, screenshot or 'not asked (AY_CONSOLE_SCREENSHOT)',
                          cls.run_log[-3000:]))

    @classmethod
    def run_protocol_client(cls):
        """protocol_hw_state.mjs against /pilot/hw/state, with the same cycles collected over ROS meanwhile."""
        ros = {}
        lock = threading.Lock()
        first = threading.Event()

        def on(m):
            with lock:
                ros[m.cycle] = m
            if m.cycle > 0:
                first.set()

        sub = rospy.Subscriber('/pilot/hw/state', YokeState, on, queue_size=2000, tcp_nodelay=True)
        first.wait(NODE_TIMEOUT)  # the clock runs and this subscription is connected
        out = os.path.join(cls.tmp, 'protocol.json')
        p = subprocess.run(['node', os.path.join(ROOT, 'test', 'web', 'protocol_hw_state.mjs'),
                            '--url', 'ws://127.0.0.1:%d/' % cls.port, '--topic', '/pilot/hw/state',
                            '--count', '30', '--out', out], capture_output=True, text=True, timeout=90)
        got = None
        if p.returncode == 0:
            with open(out) as f:
                got = json.load(f)
            # until ROS has the last decoded cycle too (bounded: a lost message only lowers the count matched)
            last = max(int(m['message']['cycle']) for m in got['messages'])
            deadline = time.time() + 10.0
            while time.time() < deadline:
                with lock:
                    if max(ros) >= last:
                        break
                time.sleep(0.05)
        sub.unregister()
        with lock:
            return {'returncode': p.returncode, 'log': p.stdout + p.stderr, 'got': got, 'ros': dict(ros)}

    def setUp(self):
        if self.skip:
            self.skipTest(self.skip)
        if self.missing:
            self.fail('the browser tests cannot run: ' + self.missing)

    def check(self, name):
        for c in self.checks:
            if c['name'] == name:
                self.assertTrue(c['ok'], '%s: %s' % (name, c['detail']))
                return c
        self.fail('step "%s" did not run (an earlier one failed?): %s' % (name, self.run_log[-2000:]))

    # ------------------------------------------------------------------------------------------ in the browser

    def test_1a_plots_of_both_yokes(self):
        self.check('plots receive data from both yokes')

    def test_1b_trip_cause_and_time(self):
        c = self.check('the injected fault shows the trip cause and its time')
        self.assertIn('peak current', c['detail'])

    def test_1c_confirmations_reset_enable(self):
        self.check('a cancelled confirmation does nothing')
        self.check('reset and enable, each confirmed, bring the yoke back')
        # Read back over ROS: the monitor is not tripped and the drive runs.
        s = latest('/pilot/safety/state', SafetyState)
        self.assertIsNotNone(s, 'no /pilot/safety/state')
        self.assertFalse(s.tripped, 'the pilot is still tripped: %s' % s.detail)
        h = latest('/pilot/hw/state', YokeState)
        self.assertIsNotNone(h, 'no /pilot/hw/state')
        self.assertEqual(h.drive_state, YokeState.DRIVE_ENABLED, 'fault bits %d' % h.fault_bits)

    def test_1c2_plot_rate(self):
        c = self.check('the page plots at least 10 updates per second')
        sys.stderr.write('plot rate: %s\n' % c['detail'])

    def test_1d_ja_in_force_and_refusal(self):
        self.check('Ja 0.5 is requested and then in force after the smoothing')
        c = self.check("an unsafe Ja shows the suite's refusal and leaves 0.5 in force")
        self.assertIn('/pilot/controller/Ja = 0.01 refused, 0.5 stays', c['detail'])
        # Read back over ROS: the controller's parameter and the Ja in force (the read-only page's 0.7 refused).
        config = latest('/pilot/controller/parameter_updates', Config)
        self.assertIsNotNone(config, 'no /pilot/controller/parameter_updates')
        ja = [d.value for d in config.doubles if d.name == 'Ja']
        self.assertEqual(ja, [0.5])
        state = latest('/pilot/controller/state', ControllerState)
        self.assertIsNotNone(state, 'no /pilot/controller/state')
        self.assertAlmostEqual(state.Ja, 0.5, delta=1e-4)

    def test_1e_recorded_session(self):
        c = self.check('a recorded session starts and stops, each confirmed')
        bag = c['detail']
        self.assertTrue(bag.endswith('.bag'), bag)
        deadline = time.time() + 20.0  # rosbag renames <bag>.active once it closed the bag
        while time.time() < deadline and not os.path.isfile(bag):
            time.sleep(0.1)
        self.assertTrue(os.path.isfile(bag), 'no %s after the stop' % bag)
        import rosbag
        with rosbag.Bag(bag) as b:
            counts = {t: i.message_count for t, i in b.get_type_and_topic_info().topics.items()}
        os.remove(bag)
        for topic in ['/pilot/hw/state', '/copilot/hw/state', '/pilot/controller/state', '/rosout']:
            self.assertGreater(counts.get(topic, 0), 0, '%s not in the bag: %s' % (topic, counts))

    def test_1f_read_only_without_token(self):
        c = self.check('without the token, on a non-loopback bridge, a control is refused')
        self.assertIn('read-only client (no token)', c['detail'])
        config = latest('/pilot/controller/parameter_updates', Config)
        self.assertEqual([d.value for d in config.doubles if d.name == 'Ja'], [0.5], 'the read-only 0.7 got through')
        h = latest('/pilot/hw/state', YokeState)
        self.assertEqual(h.drive_state, YokeState.DRIVE_ENABLED, 'the read-only disable got through')

    # ------------------------------------------------------------------------------------------ the protocol

    def test_2_protocol_decodes_hw_state(self):
        p = self.protocol
        self.assertEqual(p['returncode'], 0, p['log'])
        got, ros = p['got'], p['ros']
        self.assertEqual(got['channel']['encoding'], 'ros1')
        self.assertEqual(got['channel']['schemaName'], 'active_yoke/YokeState')
        self.assertEqual([f.split(' ')[1] for f in got['fields']], ['header'] + YOKE_FIELDS)
        matched = 0
        for m in got['messages']:
            self.assertTrue(m['roundtrip'], 'decoded and re-encoded bytes differ: %s' % m)
            d = m['message']
            r = ros.get(int(d['cycle']))
            if r is None:
                continue
            matched += 1
            for field in YOKE_FIELDS:
                self.assertEqual(type(getattr(r, field))(d[field]), getattr(r, field), 'cycle %s: %s' % (d['cycle'], field))
            self.assertEqual(int(d['header']['stamp']['sec']), r.header.stamp.secs)
            self.assertEqual(int(d['header']['stamp']['nsec']), r.header.stamp.nsecs)
        self.assertGreaterEqual(matched, 10, 'only %d of %d decoded cycles were seen over ROS' %
                                (matched, len(got['messages'])))


if __name__ == '__main__':
    rostest.rosrun(PKG, 'console_browser', ConsoleBrowser, sys.argv)
