#!/usr/bin/python3
"""Tests 7 and 9: complete recorded lockstep sessions of sim.launch, each under its own master; and the
configuration in force on the parameter server and in the bag.

Run A: 10 s (sim) of both yokes, spring coupling, the Fig. 15 pilot session on the pilot yoke (seeded sensor
noise), recorded by record.launch. Run B: the same scenario, 4 s. Test 7: bag A holds every cycle of every
yoke (hw/state and hw/command, no gap in `cycle`, from cycle 0 to the end). Test 9: the lockstep suite is
deterministic, so A and B give identical /pilot/hw/state and /copilot/hw/state sequences, field by field, over
the cycles both recorded (the simulation is causal: B is a prefix of A)."""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import yaml

import rosbag

import launch_process

PKG = 'active_yoke'
YOKE_TOPICS = ['/pilot/hw/state', '/copilot/hw/state']
FIELDS = ['cycle', 'theta_y', 'theta_m', 'omega_y', 'omega_m', 'torque_measured', 'torque_applied',
          'motor_current', 'drive_state', 'fault_bits']
WALL_LIMIT = 300.0  # [s] per session; lockstep on a loaded 2-core machine may run well below real time


def run_session(bag, duration, log):
    """One sim.launch under its own master on a free port; returns roslaunch's exit code."""
    port = launch_process.free_port()
    env = launch_process.master_env(port)
    cmd = ['roslaunch', '-p', str(port), PKG, 'sim.launch', 'lockstep:=true', 'coupling:=spring',
           'scenario:=fig15_pilot_session.yaml', 'record:=true', 'bag:=' + bag, 'duration:=%g' % duration,
           'output:=log']
    with open(log, 'w') as out:
        proc = subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            return proc.wait(timeout=WALL_LIMIT)
        except subprocess.TimeoutExpired:
            return None
        finally:
            launch_process.stop(proc, port)


def rosparam_while_running(args, keys, log, wait_key='/pilot/controller/Ja', limit=120.0):
    """Starts sim.launch `args` under its own master, waits until `wait_key` is on the server (the controller's
    reconfigure server is up), reads `keys` with `rosparam get`, stops the launch. Returns {key: value}."""
    port = launch_process.free_port()
    env = launch_process.master_env(port)
    cmd = ['roslaunch', '-p', str(port), PKG, 'sim.launch', 'output:=log'] + args
    values = {}
    with open(log, 'w') as out:
        proc = subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            deadline = time.time() + limit
            while time.time() < deadline and proc.poll() is None:
                r = subprocess.run(['rosparam', 'get', wait_key], env=env, capture_output=True, text=True)
                if r.returncode == 0:
                    break
                time.sleep(1.0)
            for k in keys:
                r = subprocess.run(['rosparam', 'get', k], env=env, capture_output=True, text=True)
                values[k] = yaml.safe_load(r.stdout) if r.returncode == 0 else None
        finally:
            values['reaped'] = launch_process.stop(proc, port)
            values['left'] = launch_process.core_pids(port)
    return values


def read_bag(path, topics):
    seqs = {t: [] for t in topics}
    with rosbag.Bag(path) as b:
        for topic, msg, _ in b.read_messages(topics=topics):
            seqs[topic].append(msg)
    return seqs


class Sessions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix='active_yoke_sessions_')
        cls.bags, cls.codes = {}, {}
        for name, duration in (('A', 10.0), ('B', 4.0)):
            bag = os.path.join(cls.dir, name + '.bag')
            cls.codes[name] = run_session(bag, duration, os.path.join(cls.dir, name + '.log'))
            cls.bags[name] = bag

    @classmethod
    def tearDownClass(cls):
        if all(c == 0 for c in cls.codes.values()):
            shutil.rmtree(cls.dir, ignore_errors=True)

    def session(self, name):
        code = self.codes[name]
        self.assertIsNotNone(code, 'session %s did not end within %g s (wall); log in %s' % (name, WALL_LIMIT, self.dir))
        self.assertTrue(os.path.exists(self.bags[name]),
                        'no bag %s (exit code %s; an unclosed bag stays .active); log in %s' % (self.bags[name], code, self.dir))
        return read_bag(self.bags[name], YOKE_TOPICS + ['/pilot/hw/command', '/copilot/hw/command'])

    def test_bag_holds_every_cycle(self):
        seqs = self.session('A')
        for topic, msgs in seqs.items():
            cycles = [m.cycle for m in msgs]
            self.assertTrue(cycles, 'nothing recorded on ' + topic)
            # Recorded in order, each cycle once (a re-sent t_0 state may repeat cycle 0).
            distinct = sorted(set(cycles))
            self.assertEqual(distinct[0], 0, '%s: the bag starts at cycle %d, cycles before it were lost' % (topic, distinct[0]))
            gaps = [(a, b) for a, b in zip(distinct, distinct[1:]) if b != a + 1]
            self.assertEqual(gaps, [], '%s: gaps in cycle (first few): %s' % (topic, gaps[:5]))
            self.assertGreaterEqual(distinct[-1], 9900, '%s: the 10 s session ends at cycle %d' % (topic, distinct[-1]))
            self.assertEqual(len(cycles) - len(distinct), cycles.count(0) - 1 if 0 in cycles else 0,
                             topic + ': a cycle other than 0 recorded twice')

    def test_two_runs_identical(self):
        a, b = self.session('A'), self.session('B')
        for topic in YOKE_TOPICS:
            sa = {m.cycle: m for m in a[topic]}
            sb = {m.cycle: m for m in b[topic]}
            common = sorted(set(sa) & set(sb))
            self.assertGreaterEqual(len(common), 3500, '%s: only %d cycles in both runs' % (topic, len(common)))
            moved = max(abs(sa[k].theta_y) for k in common)
            self.assertGreater(moved, 1e-3, topic + ': the yoke never moved; comparing rest states proves little')
            for k in common:
                for f in FIELDS:
                    va, vb = getattr(sa[k], f), getattr(sb[k], f)
                    self.assertTrue(va == vb or (va != va and vb != vb),
                                    '%s cycle %d field %s: run A %r, run B %r' % (topic, k, f, va, vb))
                self.assertEqual(sa[k].header.stamp, sb[k].header.stamp, '%s cycle %d stamp' % (topic, k))

    def test_bag_and_report_say_what_ran(self):
        self.session('A')
        with rosbag.Bag(self.bags['A']) as b:
            docs = {t: m.data for t, m, _ in b.read_messages(
                topics=['/pilot/hw/configuration', '/pilot/controller/configuration'])}
        self.assertIn('/pilot/hw/configuration', docs, 'the bag does not record the yoke configuration in force')
        hw = yaml.safe_load(docs['/pilot/hw/configuration'])
        self.assertEqual(hw['plant']['k'], 800)
        self.assertEqual(hw['rate_hz'], 1000)
        ctl = yaml.safe_load(docs['/pilot/controller/configuration'])
        self.assertEqual(ctl['pd']['Kp'], 150)
        self.assertIn('Ja = ', docs['/pilot/controller/configuration'])
        report = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts', 'session_report.py')
        out = os.path.join(self.dir, 'A_report')
        r = subprocess.run([sys.executable, report, self.bags['A'], '-o', out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        summary = open(os.path.join(out, 'summary.txt')).read()
        self.assertIn('[pilot hw configuration in force]', summary)
        self.assertIn('[pilot controller configuration in force]', summary)
        self.assertIn('k: 800', summary)

    # `rosparam get` shows the configuration in force, in real time and in lockstep, nodelets and plain nodes.
    def check_parameters(self, args, name):
        log = os.path.join(tempfile.gettempdir(), 'active_yoke_params_%s.log' % name)
        keys = ['/pilot/yoke_config/plant/k', '/copilot/yoke_config/safety/peak_current', '/yoke_config/rate_hz',
                '/pilot/controller/position_controller/pd/Kp', '/pilot/controller/Ja', '/copilot/controller/Da']
        v = rosparam_while_running(args, keys, log)
        self.assertEqual(v['/pilot/yoke_config/plant/k'], 800, 'log: ' + log)
        self.assertEqual(v['/copilot/yoke_config/safety/peak_current'], 1.8, 'log: ' + log)
        self.assertEqual(v['/yoke_config/rate_hz'], 1000, 'log: ' + log)
        self.assertEqual(v['/pilot/controller/position_controller/pd/Kp'], 150, 'log: ' + log)
        self.assertAlmostEqual(v['/pilot/controller/Ja'], 0.6, msg='the launch override Ja:=0.6 in force; log: ' + log)
        self.assertAlmostEqual(v['/copilot/controller/Da'], 0.44, msg='log: ' + log)
        # Stopped while roslaunch may still be launching nodes: nothing of it answers on its port afterwards.
        self.assertEqual(v['left'], [], 'the stopped launch left its master or rosout running; log: ' + log)
        if v['reaped']:
            print('sessions: the stopped launch left pids %s on its master port (reaped); log: %s' % (v['reaped'], log))

    def test_a_launch_stopped_while_launching_leaves_no_master(self):
        # SIGINT 0.3 s after the master answers, while roslaunch still starts the plain nodes: roslaunch itself
        # then left its master and rosout running in 2 of 3 tries (launch_process.py); stop() must end them.
        port = launch_process.free_port()
        cmd = ['roslaunch', '-p', str(port), PKG, 'sim.launch', 'output:=log', 'lockstep:=false',
               'use_nodelets:=false', 'realtime_priority:=0']
        proc = subprocess.Popen(cmd, env=launch_process.master_env(port), stdout=subprocess.DEVNULL,
                                stderr=subprocess.STDOUT, start_new_session=True)
        try:
            deadline = time.time() + 60.0
            while not launch_process.core_pids(port) and time.time() < deadline:
                time.sleep(0.05)
            self.assertTrue(launch_process.core_pids(port), 'no master on port %d within 60 s' % port)
            time.sleep(0.3)
        finally:
            reaped = launch_process.stop(proc, port)
        self.assertEqual(launch_process.core_pids(port), [], 'a master or rosout still answers on port %d' % port)
        for pid in reaped:
            self.assertFalse(os.path.exists('/proc/%d' % pid) and open('/proc/%d/stat' % pid).read().split()[2] != 'Z',
                             'pid %d, left by roslaunch, still runs' % pid)
        print('sessions: roslaunch left %s on its port (reaped)' % (reaped or 'nothing'))

    def test_parameters_lockstep_nodelets(self):
        self.check_parameters(['lockstep:=true', 'Ja:=0.6', 'duration:=1000'], 'lockstep')

    def test_parameters_realtime_plain_nodes(self):
        self.check_parameters(['lockstep:=false', 'Ja:=0.6', 'use_nodelets:=false', 'realtime_priority:=0'], 'realtime')


if __name__ == '__main__':
    import rostest
    rostest.rosrun(PKG, 'sessions', Sessions)
