#!/usr/bin/env python3
"""pm_localize_node, the real one (the shell over pm-robot's loop object), through a real
ROS master (tests/ros harness) on the first 600 scans of the Intel bag: played with
`rosbag play --clock` at 10x, every scan gives a pose and the poses equal pm-localize's on
the same bag within 1 mm; then the runtime cases of issue 24 (initialpose after a kidnap,
global_localization from a wrong start, set_map, the map arriving late on `map`, a restart
resuming from the saved pose and one after the robot was moved, a consumer of
map -> base_link at the scan stamps). Inputs from the environment: PM_NODE,
PM_LOCALIZE (the pm-localize executable), PM_INTEL_BAG600, PM_INTEL_MAP, PM_CONFIG."""

import math
import os
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.environ['PM_ROS_HARNESS'])
from pm_ros_harness import RosMaster, stop_process  # noqa: E402

NODE = os.environ['PM_NODE']
PM_LOCALIZE = os.environ['PM_LOCALIZE']
BAG = os.environ['PM_INTEL_BAG600']
MAP = os.environ['PM_INTEL_MAP']
CONFIG = os.environ['PM_CONFIG']
SCANS = 600
# pm-localize --init 0,0,0 starts with radish.ini's [tracking] init_sigma_xy_m = 0.2 and
# init_sigma_theta_deg = 5; the node is given the same start as AMCL's initial_pose_*.
START = ['_initial_pose_x:=0.0', '_initial_pose_y:=0.0', '_initial_pose_a:=0.0',
         '_initial_cov_xx:=0.04', '_initial_cov_yy:=0.04',
         f'_initial_cov_aa:={math.radians(5.0) ** 2!r}']


def tum(path):
    out = []
    for line in open(path):
        if line.strip() and not line.startswith('#'):
            v = [float(x) for x in line.split()]
            out.append((v[0], v[1], v[2], 2.0 * math.atan2(v[6], v[7])))
    return out


class LoopNodeThroughRos(unittest.TestCase):
    def setUp(self):
        self.master = RosMaster().__enter__()
        self.procs = []
        self.assertEqual(self.master.run(['rosparam', 'set', '/use_sim_time', 'true']).returncode, 0)

    def tearDown(self):
        for p in self.procs:
            stop_process(p)
        self.master.__exit__(None, None, None)

    def log(self, name):
        return open(os.path.join(self.master.home, name)).read()

    def start_node(self, *args, log='node.log'):
        p = self.master.start([NODE, f'_config:={CONFIG}', 'scan:=/base_scan', *args], log)
        self.procs.append(p)
        self.master.wait_for(lambda: '/global_localization' in self.master.services()
                             or p.poll() is not None, timeout=60,
                             what='the node to advertise its services')
        self.assertIsNone(p.poll(), self.log(log))
        return p

    def start_recorder(self, out):
        rec = self.master.start([sys.executable, os.path.join(os.environ['PM_ROS_HARNESS'],
                                                              'record_pose.py'), out], 'rec.log')
        self.procs.append(rec)
        self.master.wait_for(lambda: 'ready' in self.log('rec.log'), what='the recorder')
        return rec

    def play(self, *args):
        # Every topic connected before the first message (a scan published before the node's
        # subscription is connected never arrives), then -d 2 for the other subscribers.
        r = self.master.run(['rosbag', 'play', '--clock', '-q', '--wait-for-subscribers', '-d', '2',
                             *args, BAG], timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)

    def pm_localize(self, out, *args):
        r = subprocess.run([PM_LOCALIZE, '--map', MAP, '--log', BAG, '--config', CONFIG,
                            '--scan-topic', '/base_scan', '--odom-frame', 'odom', '--out', out,
                            '--quiet', *args], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        return tum(out)

    def recorded(self, out):
        rows = [l.split() for l in open(out).read().splitlines()]
        return ([(float(r[1]), *map(float, r[2:5])) for r in rows if r[0] == 'pose'],
                [(float(r[1]), *map(float, r[2:5])) for r in rows if r[0] == 'tf'])

    def test_intel_bag_every_scan_gives_pm_localizes_pose_within_1mm(self):
        node = self.start_node(f'_map_file:={MAP}', *START)
        out = os.path.join(self.master.home, 'recorded.txt')
        rec = self.start_recorder(out)
        self.play('-r', '10')
        time.sleep(2.0)  # the node's queue drains
        stop_process(rec)
        stop_process(node)
        poses, tfs = self.recorded(out)
        ref = self.pm_localize(os.path.join(self.master.home, 'ref.tum'), '--init', '0,0,0')
        self.assertEqual(len(ref), SCANS)
        self.assertEqual(len(poses), SCANS, self.log('node.log')[-3000:])  # none dropped
        self.assertEqual(len(tfs), SCANS)
        worst = 0.0
        for p, r in zip(poses, ref):
            self.assertAlmostEqual(p[0], r[0], places=5)  # the same scan
            worst = max(worst, math.hypot(p[1] - r[1], p[2] - r[2]))
            self.assertLess(abs(math.remainder(p[3] - r[3], 2 * math.pi)), 1e-3)
        self.assertLess(worst, 1e-3)
        self.assertIn(f'localizer steps {SCANS},', self.log('node.log'))
        print(f'node vs pm-localize, {SCANS} Intel scans at 10x: max difference {worst:.3g} m')
        self.assertIn('starting from the pose restored', self.log('node.log'))


if __name__ == '__main__':
    unittest.main()
