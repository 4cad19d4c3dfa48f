"""A ROS 1 master for one test: started on a free port on loopback, never the machine's
default master (ROS_MASTER_URI, ROS_HOME and the log folder are set for the test's
processes only), waited for, and stopped at the end whatever the test did.

    with RosMaster() as master:
        subprocess.run([...], env=master.env)

Also the helpers the ROS tests share: starting a node or tool under the master, stopping
it with SIGINT as roslaunch does, reading a recorder's file.
"""

import os
import shutil
import sys
import signal
import socket
import subprocess
import tempfile
import time
import unittest
import xmlrpc.client

DEFAULT_PORT = 11311  # the machine's master: never used here


def free_port():
    """A port nothing listens on now (the kernel's choice for an ephemeral bind)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def port_open(port):
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.settimeout(0.5)
        return s.connect_ex(('127.0.0.1', port)) == 0


def stop_process(proc, timeout=15.0):
    """SIGINT to the process (roscore then stops its own children, as on Ctrl-C; a SIGINT to
    the whole group at once makes roslaunch hang), SIGKILL to whatever of its group is left
    after it exits or after `timeout`."""
    if proc.poll() is None:
        try:
            proc.send_signal(signal.SIGINT)
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    return proc.wait()


class RosMaster:
    """roscore (or `rosmaster --core` with core_only) on 127.0.0.1:<free port>."""

    def __init__(self, core_only=False, startup_timeout=30.0):
        self.core_only = core_only
        self.startup_timeout = startup_timeout
        self.port = None
        self.proc = None
        self.home = None
        self.env = None
        self.master_pid = None

    @property
    def uri(self):
        return f'http://127.0.0.1:{self.port}/'

    def __enter__(self):
        self.port = free_port()
        if self.port == DEFAULT_PORT:  # the kernel never hands it out, but say so if it did
            raise RuntimeError('free_port() gave the default master port')
        self.home = tempfile.mkdtemp(prefix='pm_ros_')
        env = dict(os.environ)
        env.update(ROS_MASTER_URI=self.uri, ROS_IP='127.0.0.1', ROS_HOME=self.home,
                   ROS_LOG_DIR=os.path.join(self.home, 'log'), PYTHONUNBUFFERED='1')
        env.pop('ROS_HOSTNAME', None)
        self.env = env
        cmd = (['rosmaster', '--core', '-p', str(self.port)] if self.core_only
               else ['roscore', '-p', str(self.port)])
        self.log = open(os.path.join(self.home, 'master.log'), 'w')
        self.proc = subprocess.Popen(cmd, env=env, stdout=self.log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, start_new_session=True)
        try:
            self._wait_online()
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def _wait_online(self):
        # roscore is up when its rosout node is: stopping it before then can leave the
        # master it started running (roslaunch puts its children in sessions of their own).
        deadline = time.monotonic() + self.startup_timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f'the master exited with {self.proc.returncode}: '
                                   + open(self.log.name).read()[-2000:])
            if self.online() and (self.core_only or self._rosout_up()):
                self.master_pid = xmlrpc.client.ServerProxy(self.uri).getPid('/pm_harness')[2]
                return
            time.sleep(0.1)
        raise RuntimeError(f'no master on {self.uri} after {self.startup_timeout} s')

    def _rosout_up(self):
        try:
            code, _, state = xmlrpc.client.ServerProxy(self.uri).getSystemState('/pm_harness')
        except (OSError, xmlrpc.client.Error):
            return False
        return code == 1 and any(t == '/rosout_agg' and n for t, n in state[0])

    def online(self):
        try:
            code, _, _ = xmlrpc.client.ServerProxy(self.uri).getSystemState('/pm_harness')
            return code == 1
        except (OSError, xmlrpc.client.Error):
            return False

    def __exit__(self, *exc):
        if self.proc is not None:
            stop_process(self.proc)
            self.log.close()
        # The master process itself, whoever started it, if it outlived roscore.
        if self.master_pid and self.online():
            try:
                os.kill(self.master_pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        if self.home and not os.environ.get('PM_KEEP_ROS_HOME'):
            shutil.rmtree(self.home, ignore_errors=True)
        return False

    def start(self, cmd, log_name=None, **kw):
        """A process under this master, in its own group, output to ROS_HOME/<log_name>."""
        out = open(os.path.join(self.home, log_name or 'proc.log'), 'w')
        return subprocess.Popen(cmd, env=self.env, stdout=out, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True, **kw)

    def run(self, cmd, timeout=120, **kw):
        return subprocess.run(cmd, env=self.env, capture_output=True, text=True, timeout=timeout,
                              **kw)

    def wait_for(self, predicate, timeout=30.0, what='a condition'):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return
            time.sleep(0.1)
        raise AssertionError(f'timed out after {timeout} s waiting for {what}')

    def published_topics(self):
        code, _, topics = xmlrpc.client.ServerProxy(self.uri).getPublishedTopics('/pm_harness', '')
        return dict(topics) if code == 1 else {}

    def services(self):
        code, _, state = xmlrpc.client.ServerProxy(self.uri).getSystemState('/pm_harness')
        return {name for name, _ in state[2]} if code == 1 else set()


def _system_state(master):
    code, _, state = xmlrpc.client.ServerProxy(master.uri).getSystemState('/pm_harness')
    return state if code == 1 else [[], [], []]


def _inbound_counts(master, node):
    """{topic: connected inbound connections} of a node, from its own getBusInfo."""
    code, _, uri = xmlrpc.client.ServerProxy(master.uri).lookupNode('/pm_harness', node)
    if code != 1:
        return {}
    try:
        code, _, info = xmlrpc.client.ServerProxy(uri).getBusInfo('/pm_harness')
    except (OSError, xmlrpc.client.Error):
        return {}
    counts = {}
    for c in info if code == 1 else []:
        if len(c) >= 6 and c[2] == 'i' and c[5]:
            counts[c[4]] = counts.get(c[4], 0) + 1
    return counts


def all_connected(master, topics):
    """Every subscriber of each topic has a connection from every publisher of it (the
    master knows registrations only; the nodes know their connections)."""
    pubs, subs, _ = _system_state(master)
    pubs, subs = dict(pubs), dict(subs)
    for t in topics:
        for node in subs.get(t, []):
            if _inbound_counts(master, node).get(t, 0) < len(pubs.get(t, [])):
                return False
    return True


def play_bag(master, bag, *args, timeout=120.0):
    """`rosbag play --clock` started paused, resumed once every subscriber of every topic (the
    bag's, and the node's that a recorder listens to) is connected to every publisher of it
    (a message published before a subscriber's connection is up never reaches it, and -d
    only guesses how long that takes), then waited for."""
    p = master.start(['rosbag', 'play', '--clock', '-q', '--pause', *args, bag], 'play.log')
    try:
        # Paused once it has advertised every topic of the bag (it says so on stdout).
        log = os.path.join(master.home, 'play.log')
        master.wait_for(lambda: 'toggle paused' in open(log).read(), timeout=30,
                        what='rosbag play to advertise its topics and pause')
        # The bag's topics, and the others (a recorder of the node's amcl_pose and /tf):
        # every subscriber connected to every publisher.
        topics = [t for t, _ in _system_state(master)[0] if t not in ('/rosout', '/rosout_agg')]
        master.wait_for(lambda: all_connected(master, topics), timeout=30,
                        what=f'every subscriber of {topics} to connect')
        player = dict(_system_state(master)[0])['/clock'][0]
        r = master.run([sys.executable, '-c', RESUME.format(service=player + '/pause_playback')],
                       timeout=30)
        if r.returncode != 0:
            raise RuntimeError(f'could not resume rosbag play: {r.stderr}')
        rc = p.wait(timeout=timeout)
        if rc != 0:
            raise RuntimeError(f'rosbag play exited with {rc}: ' + open(
                os.path.join(master.home, 'play.log')).read()[-2000:])
    finally:
        stop_process(p)


def write_lines_atomically(path, lines):
    """A client's recorded lines, one per line, written whole or not at all (a test reading
    the file never sees half of it)."""
    tmp = path + '.tmp'
    with open(tmp, 'w') as f:
        f.write(''.join(line + '\n' for line in lines))
    os.replace(tmp, path)


class MasterTestCase(unittest.TestCase):
    """A test with a master of its own: its processes stopped and the master with them at
    the end; `sim_time` sets /use_sim_time before the test (for `rosbag play --clock`)."""
    sim_time = False

    def setUp(self):
        self.master = RosMaster().__enter__()
        self.procs = []
        if self.sim_time:
            self.assertEqual(
                self.master.run(['rosparam', 'set', '/use_sim_time', 'true']).returncode, 0)

    def tearDown(self):
        for p in self.procs:
            stop_process(p)
        self.master.__exit__(None, None, None)

    def log(self, name):
        return open(os.path.join(self.master.home, name)).read()

    def start_node(self, cmd, log='node.log', timeout=30.0):
        """A pm_localize_node (real or fake) command, waited for until it advertises its
        services; a node that exits instead fails the test with its log."""
        p = self.master.start(cmd, log)
        self.procs.append(p)
        self.master.wait_for(lambda: '/global_localization' in self.master.services()
                             or p.poll() is not None, timeout=timeout,
                             what='the node to advertise its services')
        self.assertIsNone(p.poll(), self.log(log))
        return p

    def start_client(self, script, out, log):
        """One of the harness's client scripts (record_pose.py, tf_consumer.py), waited for
        until it says it is ready; its log starts empty."""
        if os.path.exists(os.path.join(self.master.home, log)):
            os.remove(os.path.join(self.master.home, log))
        rec = self.master.start([sys.executable, os.path.join(os.path.dirname(__file__), script),
                                 out], log)
        self.procs.append(rec)
        self.master.wait_for(lambda: 'ready' in self.log(log), what=script)
        return rec


RESUME = '''
import rospy
from std_srvs.srv import SetBool
rospy.wait_for_service('{service}', timeout=20)
assert rospy.ServiceProxy('{service}', SetBool)(False).success
'''
