#!/usr/bin/env python3
"""The install space as a bench PC gets it (issue 23), checked by scripts/test.sh after the other tests:

  install           `make install` of the build into a fresh temporary prefix (configured with that prefix, the
                    prefix set back afterwards)
  installed_files   every program and library of the devel space is in the prefix, with the headers, the
                    generated message / reconfigure headers and Python modules, launch files, configs, URDF, RViz
  environment       in a clean environment with only <prefix>/setup.bash sourced, outside the source tree:
                    rospack finds the package in the prefix; the tools run from rosrun (yoke_sim on an installed
                    scenario, the CAN tools, the scripts)
  launch_1khz       `roslaunch active_yoke sim.launch lockstep:=true` from the prefix: both yokes advance 1000
                    cycles per sim second and end enabled, dynamic_reconfigure answers, the URDF is loaded, and
                    every suite program and the nodelet library come from the prefix (test/install/check_launch.py)
  downstream        test/install/downstream, a catkin package that find_package(catkin COMPONENTS active_yoke)s
                    the prefix and links the ROS-free core only, builds and runs (and needs no libroscpp)
  catkin_lint       `catkin_lint -W1 --strict` on the package: no error, no warning

Each check is a test case of <results>/active_yoke/install_check.xml (JUnit), so catkin_test_results and
scripts/lib/count_results.py count them. A failed check leaves its log in <build>/install_check/.
Usage: install_check.py --build BUILD_DIR --results TEST_RESULTS_DIR [--keep]
"""
import argparse
import os
import pathlib
import random
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import re
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[2]
PKG = 'active_yoke'
LAUNCH_DURATION = 5.0  # sim seconds of the lockstep launch


# XML 1.0 has no place for control characters (roslaunch's colour escapes): drop them from logs put in the report.
_NOT_XML = re.compile('[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]')


def xml_text(text):
    return _NOT_XML.sub('', text)


class Checks:
    def __init__(self, log_dir):
        self.cases = []  # (name, seconds, failure message or None, output)
        self.log_dir = log_dir

    def record(self, name, started, failure, output):
        self.cases.append((name, time.monotonic() - started, failure, output))
        (self.log_dir / ('%s.log' % name)).write_text(output)
        print('[install_check] %-16s %s' % (name, 'ok' if failure is None else 'FAILED: ' + failure), flush=True)
        if failure is not None:
            print('\n'.join(output.splitlines()[-25:]), flush=True)

    def write_junit(self, path):
        suite = ET.Element('testsuite', name='install_check', tests=str(len(self.cases)),
                           failures=str(sum(1 for c in self.cases if c[2] is not None)), errors='0')
        for name, seconds, failure, output in self.cases:
            case = ET.SubElement(suite, 'testcase', classname='active_yoke.install_check', name=name,
                                 time='%.3f' % seconds)
            if failure is not None:
                ET.SubElement(case, 'failure', message=xml_text(failure)).text = xml_text(output[-20000:])
            ET.SubElement(case, 'system-out').text = xml_text(output[-5000:])
        path.parent.mkdir(parents=True, exist_ok=True)
        ET.ElementTree(suite).write(path, encoding='utf-8', xml_declaration=True)


def run(cmd, timeout, env=None, cwd=None):
    """(returncode, combined output); a timeout is returncode -1."""
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout, env=env,
                           cwd=cwd, text=True, errors='replace')
        return p.returncode, p.stdout
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode(errors='replace') if isinstance(e.stdout, bytes) else (e.stdout or '')
        return -1, out + '\n(timed out after %d s)' % timeout


def cache_value(build, key):
    for line in (build / 'CMakeCache.txt').read_text().splitlines():
        if line.startswith(key + ':'):
            return line.split('=', 1)[1]
    return None


def configure_env(build):
    """os.environ without the devel space of `build` (scripts/test.sh has sourced it): catkin writes the
    workspaces of CMAKE_PREFIX_PATH at configure time into the install space's setup files as its parents, and
    the devel space's would put the source tree on the installed package's path."""
    env = dict(os.environ)
    devel = str(pathlib.Path(build).resolve() / "devel")
    for key in ('CMAKE_PREFIX_PATH', 'ROS_PACKAGE_PATH', 'LD_LIBRARY_PATH', 'PKG_CONFIG_PATH', 'PYTHONPATH'):
        if key in env:
            kept = [p for p in env[key].split(':') if p and not p.startswith(devel) and p != str(ROOT)]
            env[key] = ':'.join(kept)
    return env


def clean_env(prefix):
    """The environment of a shell that sourced only <prefix>/setup.bash (and /opt/ros/noetic on Ubuntu)."""
    script = 'source %s/setup.bash && env -0' % prefix
    base = {'HOME': os.environ.get('HOME', '/root'), 'PATH': '/usr/bin:/bin:/usr/sbin:/sbin',
            'LANG': 'C.UTF-8', 'ROS_HOME': str(prefix / '.ros')}
    out = subprocess.run(['bash', '-c', script], env=base, stdout=subprocess.PIPE, check=True).stdout
    env = dict(item.split('=', 1) for item in out.decode().split('\0') if '=' in item)
    env.pop('ROS_MASTER_URI', None)
    return env


def free_port():
    for _ in range(50):
        port = random.randint(12000, 20000)
        with socket.socket() as s:
            try:
                s.bind(('127.0.0.1', port))
                return port
            except OSError:
                continue
    raise RuntimeError('no free port')


def check_install(checks, build, prefix):
    started = time.monotonic()
    old_prefix = cache_value(build, 'CMAKE_INSTALL_PREFIX') or '/usr/local'
    out = ''
    try:
        code, o = run(['cmake', '-DCMAKE_INSTALL_PREFIX=%s' % prefix, str(build)], 600, env=configure_env(build))
        out += o
        if code != 0:
            return checks.record('install', started, 'cmake -DCMAKE_INSTALL_PREFIX=%s failed' % prefix, out)
        code, o = run(['make', '-C', str(build), '--no-print-directory', 'install'], 1800, env=configure_env(build))
        out += o
        failure = None if code == 0 else 'make install failed (exit %d)' % code
    finally:
        code, o = run(['cmake', '-DCMAKE_INSTALL_PREFIX=%s' % old_prefix, str(build)], 600, env=configure_env(build))
        out += '\n(install prefix set back to %s)\n' % old_prefix + o[-2000:]
    checks.record('install', started, failure, out)
    return failure is None


def check_files(checks, build, prefix):
    started = time.monotonic()
    missing = []
    devel = build / 'devel'
    # every program of the devel space (not the test binaries, not the PCH host)
    for f in sorted((devel / 'lib' / PKG).iterdir()):
        if not f.is_file() or not os.access(f, os.X_OK):
            continue
        if f.name.startswith(('test_', 'rostest_', 'ay_pch_')):
            continue
        if not (prefix / 'lib' / PKG / f.name).is_file():
            missing.append('lib/%s/%s' % (PKG, f.name))
    for f in sorted((devel / 'lib').glob('lib%s_*.so' % PKG)):
        if not (prefix / 'lib' / f.name).is_file():
            missing.append('lib/' + f.name)
    expected = [
        'setup.bash', 'share/%s/package.xml' % PKG, 'share/%s/nodelet_plugins.xml' % PKG,
        'share/%s/cmake/%sConfig.cmake' % (PKG, PKG),
        'share/%s/launch/sim.launch' % PKG, 'share/%s/launch/yoke.launch' % PKG,
        'share/%s/config/yoke.yaml' % PKG, 'share/%s/config/bench.yaml' % PKG, 'share/%s/config/yokes.rviz' % PKG,
        'share/%s/config/controllers/pd.yaml' % PKG, 'share/%s/config/scenarios/free_step.yaml' % PKG,
        'share/%s/urdf/yokes.urdf' % PKG,
        'include/%s/core/util/bound.h' % PKG, 'include/%s/core/util/realtime_priority.h' % PKG,
        'include/%s/core/config/yoke_config.h' % PKG,
        'include/%s/YokeState.h' % PKG, 'include/%s/ControllerReconfigureConfig.h' % PKG,
        'include/%s/CouplingConfig.h' % PKG,
        'lib/%s/sim.sh' % PKG, 'lib/%s/session_report.py' % PKG, 'lib/%s/loop_benchmark' % PKG,
    ]
    missing += [e for e in expected if not (prefix / e).exists()]
    pys = list(prefix.glob('lib/python3*/*-packages/%s/msg/_YokeState.py' % PKG))
    cfgs = list(prefix.glob('lib/python3*/*-packages/%s/cfg/ControllerReconfigureConfig.py' % PKG))
    if not pys:
        missing.append('lib/python3/dist-packages/%s/msg/_YokeState.py' % PKG)
    if not cfgs:
        missing.append('lib/python3/dist-packages/%s/cfg/ControllerReconfigureConfig.py' % PKG)
    listing = subprocess.run(['find', str(prefix), '-type', 'f'], stdout=subprocess.PIPE, text=True).stdout
    out = 'installed files:\n' + listing + ('\nmissing:\n' + '\n'.join(missing) if missing else '')
    checks.record('installed_files', started, ('missing from the install space: ' + ', '.join(missing))
                  if missing else None, out)


def check_environment(checks, prefix, env, work):
    started = time.monotonic()
    out, failures = '', []

    def step(cmd, expect=None, timeout=120):
        nonlocal out
        code, o = run(cmd, timeout, env=env, cwd=str(work))
        out += '$ %s\n%s\n' % (' '.join(cmd), o)
        if code != 0:
            failures.append('`%s` exited %d' % (' '.join(cmd), code))
        elif expect is not None and expect not in o:
            failures.append('`%s` did not print %r' % (' '.join(cmd), expect))
        return o

    share = prefix / 'share' / PKG
    found = step(['rospack', 'find', PKG]).strip()
    if found and os.path.realpath(found) != os.path.realpath(share):
        failures.append('rospack find %s gives %s, not %s' % (PKG, found, share))
    if str(ROOT) in env.get('ROS_PACKAGE_PATH', '') or str(ROOT) in env.get('CMAKE_PREFIX_PATH', ''):
        failures.append('the source tree is on the package path: %s' % env.get('ROS_PACKAGE_PATH'))
    step(['rosrun', PKG, 'yoke_sim', str(share / 'config' / 'scenarios' / 'free_step.yaml'),
          '--csv', str(work / 'free_step.csv')], timeout=300)
    if not (work / 'free_step.csv').is_file():
        failures.append('yoke_sim wrote no CSV')
    step(['rosrun', PKG, 'yoke_analysis', '--help'])
    for tool in ('can_hub', 'can_dump', 'virtual_can_bench'):
        step(['rosrun', PKG, tool, '--help'])
    for script in ('session_report.py', 'plot_csv.py', 'loop_benchmark', 'trip_latency_benchmark'):
        step(['rosrun', PKG, script, '--help'])
    checks.record('environment', started, '; '.join(failures) or None, out)


def check_launch(checks, prefix, env, work):
    started = time.monotonic()
    port = free_port()
    lenv = dict(env, ROS_MASTER_URI='http://localhost:%d' % port)
    launch_log = work / 'roslaunch.log'
    with open(launch_log, 'w') as log:
        launch = subprocess.Popen(
            ['roslaunch', '-p', str(port), PKG, 'sim.launch', 'lockstep:=true', 'duration:=%g' % LAUNCH_DURATION,
             'scenario:=free_step.yaml', 'output:=log'],
            env=lenv, cwd=str(work), stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        code, out = run([sys.executable, str(ROOT / 'test' / 'install' / 'check_launch.py'), '--prefix', str(prefix),
                         '--source', str(ROOT), '--duration', str(LAUNCH_DURATION), '--timeout', '300'],
                        420, env=lenv, cwd=str(work))
    finally:
        try:
            launch.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, 15)
            launch.wait(timeout=30)
    out += '\n--- roslaunch (exit %s) ---\n' % launch.returncode + launch_log.read_text()[-20000:]
    failure = None
    if code != 0:
        failure = 'the launch from the install space failed its checks (%s)' % (
            '; '.join(l[6:] for l in out.splitlines() if l.startswith('FAIL: ')) or 'exit %d' % code)
    checks.record('launch_1khz', started, failure, out)


def check_downstream(checks, prefix, env, work):
    started = time.monotonic()
    bdir = work / 'downstream_build'
    out, failure = '', None
    for cmd in (['cmake', '-S', str(ROOT / 'test' / 'install' / 'downstream'), '-B', str(bdir),
                 '-DPYTHON_EXECUTABLE=/usr/bin/python3', '-DCATKIN_ENABLE_TESTING=OFF'],
                ['make', '-C', str(bdir), '--no-print-directory']):
        code, o = run(cmd, 900, env=env, cwd=str(work))
        out += '$ %s\n%s\n' % (' '.join(cmd), o)
        if code != 0:
            failure = '`%s` failed (exit %d)' % (' '.join(cmd[:2]), code)
            break
    if failure is None:
        exe = next(iter(sorted(bdir.glob('devel/lib/active_yoke_downstream_check/use_core'))), None)
        if exe is None:
            failure = 'use_core was not built'
        else:
            code, o = run([str(exe), str(prefix / 'share' / PKG / 'config' / 'yoke.yaml')], 60, env=env)
            out += '$ use_core\n%s\n' % o
            ldd = run(['ldd', str(exe)], 60, env=env)[1]
            out += '$ ldd use_core\n%s\n' % ldd
            if code != 0:
                failure = 'use_core failed (exit %d)' % code
            elif 'libroscpp' in ldd:
                failure = 'use_core needs libroscpp: the core it links is not ROS-free'
            elif str(prefix) not in ldd:
                failure = 'use_core does not load the core libraries from the install prefix'
    checks.record('downstream', started, failure, out)


def check_lint(checks):
    started = time.monotonic()
    if shutil.which('catkin_lint') is None:
        return checks.record('catkin_lint', started, 'catkin_lint is not installed (scripts/lib/common.sh)', '')
    code, out = run(['catkin_lint', '-W1', '--strict', '.'], 300, cwd=str(ROOT))
    checks.record('catkin_lint', started, None if code == 0 else 'catkin_lint -W1 reports problems', out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--build', required=True, type=pathlib.Path)
    ap.add_argument('--results', required=True, type=pathlib.Path)
    ap.add_argument('--keep', action='store_true', help='keep the temporary prefix')
    args = ap.parse_args()
    build = args.build.resolve()
    log_dir = build / 'install_check'
    shutil.rmtree(log_dir, ignore_errors=True)
    log_dir.mkdir(parents=True)
    checks = Checks(log_dir)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix='active_yoke_install_'))
    prefix, work = tmp / 'prefix', tmp / 'work'
    work.mkdir()
    try:
        if check_install(checks, build, prefix):
            check_files(checks, build, prefix)
            env = clean_env(prefix)
            check_environment(checks, prefix, env, work)
            check_launch(checks, prefix, env, work)
            check_downstream(checks, prefix, env, work)
        check_lint(checks)
    finally:
        checks.write_junit(args.results / PKG / 'install_check.xml')
        if args.keep:
            print('[install_check] prefix kept: %s' % prefix)
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    return 1 if any(c[2] is not None for c in checks.cases) else 0


if __name__ == '__main__':
    sys.exit(main())
