#!/usr/bin/python3
"""Issue 20, item 1: a bad feel profile stops the controller at start-up, naming what is wrong.

Each case runs `roslaunch -p <port> active_yoke yoke.launch profile:=...` under its own master (the controller is
required: its death ends the launch) and reads what the launch printed:
  - a malformed profile (force.damping = -1): the key, the value and the allowed range;
  - an unsafe profile (inertia 0.08 kg.m^2 below the smallest safe one): the reason and the nearest safe value;
  - an unknown name, as a plain node (use_nodelets:=false): the shipped profiles named.
The good path (a profile in force from start-up) is feel_inputs.test and feel_switch.test."""
import os
import subprocess
import unittest

import launch_process

PKG = 'active_yoke'
WALL_LIMIT = 120.0  # [s] per launch
HERE = os.path.dirname(os.path.abspath(__file__))


def launch(*args):
    """roslaunch yoke.launch `args` under its own master; returns (exit code or None on timeout, output)."""
    port = launch_process.free_port()
    env = launch_process.master_env(port)
    cmd = ['roslaunch', '-p', str(port), PKG, 'yoke.launch', 'yoke:=pilot', 'output:=screen'] + list(args)
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=WALL_LIMIT)
        return proc.returncode, out
    except subprocess.TimeoutExpired:
        launch_process.stop(proc, port)
        out, _ = proc.communicate()
        return None, out
    finally:
        # The required controller dies while roslaunch may still be launching: its master must not outlive it.
        launch_process.stop(proc, port)


class FeelStartup(unittest.TestCase):
    def check_fatal(self, out, *needles):
        fatal = [l for l in out.splitlines() if 'cannot start' in l and 'controller' in l]
        self.assertTrue(fatal, 'no fatal start-up message of the controller in:\n' + out[-4000:])
        for n in needles:
            self.assertIn(n, fatal[0])
        self.assertIn('process has died', out)  # required: the launch ends with it

    def test_malformed_profile_names_key_value_and_range(self):
        rc, out = launch('profile:=' + os.path.join(HERE, 'feel', 'bad_damping.yaml'))
        self.assertIsNotNone(rc, 'the launch did not end:\n' + out[-4000:])
        self.check_fatal(out, '/pilot/controller/profile', 'force.damping = -1', 'must be a finite number in [0, 50]',
                         'N.m.s/rad')

    def test_unsafe_profile_names_the_nearest_safe_inertia(self):
        rc, out = launch('profile:=' + os.path.join(HERE, 'feel', 'unsafe_light.yaml'))
        self.assertIsNotNone(rc, 'the launch did not end:\n' + out[-4000:])
        self.check_fatal(out, 'unsafe', 'inertia = 0.08 kg.m^2', 'nearest safe value: inertia >= ')

    def test_unknown_profile_as_a_plain_node_names_the_shipped_ones(self):
        rc, out = launch('profile:=no_such_profile', 'use_nodelets:=false')
        self.assertIsNotNone(rc, 'the launch did not end:\n' + out[-4000:])
        self.check_fatal(out, 'no_such_profile', 'light_aircraft_pitch, paper_linear, transport_pitch')


if __name__ == '__main__':
    import rostest
    rostest.rosrun(PKG, 'feel_startup', FeelStartup)
