"""A roslaunch under its own master on a free port, for the Python rostests that start one (sessions.py,
feel_startup.py), and its clean stop.

roslaunch starts the master and rosout in sessions of their own, so a SIGINT to the launch's process group does not
reach them: roslaunch stops them itself, except when the SIGINT comes while it is still launching nodes (it then
fails with "cannot add process ... after process monitor has been shut down" and leaves both running; seen in a CI
run of sessions.test). stop() ends the launch and then whatever still serves its master port."""
import os
import signal
import socket
import subprocess
import time
import xmlrpc.client


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def master_env(port):
    env = dict(os.environ)
    env['ROS_MASTER_URI'] = 'http://localhost:%d' % port
    env.pop('ROS_NAMESPACE', None)
    return env


def _pid_of(uri, caller='/launch_process'):
    try:
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(caller)
        return pid if code == 1 else None
    except (OSError, xmlrpc.client.Error):
        return None


def core_pids(port):
    """The pids of the master on `port` and of its /rosout node, those that answer."""
    master = 'http://localhost:%d' % port
    pids = []
    try:
        code, _, uri = xmlrpc.client.ServerProxy(master).lookupNode('/launch_process', '/rosout')
        if code == 1:
            pid = _pid_of(uri)
            if pid:
                pids.append(pid)
    except (OSError, xmlrpc.client.Error):
        pass
    pid = _pid_of(master)
    if pid:
        pids.append(pid)
    return pids


def _alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True


def stop(proc, port, wait=30.0):
    """SIGINT to the launch's process group (started with start_new_session=True), SIGKILL after `wait` s; then
    SIGINT, SIGKILL after 10 s, to a master and rosout still on `port`. Returns the pids that had to be reaped."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGINT)
        except ProcessLookupError:
            pass
        try:
            proc.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    left = core_pids(port)
    for pid in left:
        os.kill(pid, signal.SIGINT)
    deadline = time.time() + 10.0
    while any(_alive(p) for p in left) and time.time() < deadline:
        time.sleep(0.1)
    for pid in left:
        if _alive(pid):
            os.kill(pid, signal.SIGKILL)
    return left
