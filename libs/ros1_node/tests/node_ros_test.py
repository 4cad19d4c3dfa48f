#!/usr/bin/env python3
"""pm_localize_node's shell through a real ROS master (tests/ros harness), over the fake
port of fake_port_node.cpp (which logs every call and answers each scan with
kOffset (+) odometry): the Intel bag played with `rosbag play --clock` reaches the port scan
by scan with the odometry and mounting at each scan's stamp, amcl_pose and map -> odom come
back, the last pose is written to ~initial_pose_* on shutdown; a malformed initialpose is
refused with a log line; the services and the map topic reach the port; an unknown
parameter stops the node. Inputs from the environment: PM_FAKE_NODE, PM_INTEL_BAG,
PM_INTEL_LOG (the CARMEN log the bag was made from: the oracle for stamps and odometry)."""

import bz2
import math
import os
import sys
import unittest

sys.path.insert(0, os.environ['PM_ROS_HARNESS'])
from pm_ros_harness import MasterTestCase, play_bag, stop_process  # noqa: E402

NODE = os.environ['PM_FAKE_NODE']
BAG = os.environ['PM_INTEL_BAG']
LOG = os.environ['PM_INTEL_LOG']
OFFSET = (1.0, -2.0, 0.3)
PARAMS = ['_config:=configs/radish.ini', '_map_file:=intel.pmmap']


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    th = math.remainder(a[2] + b[2], 2 * math.pi)
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], th)


def carmen_lines():
    """(ipc stamp text, logger time, odometry pose) of every FLASER line, in logger-time
    order as the bag holds them (make_intel_bag.py)."""
    out = []
    with bz2.open(LOG, 'rt') as f:
        for line in f:
            tok = line.split()
            if tok and tok[0] == 'FLASER':
                rest = tok[2 + int(tok[1]):]
                out.append((rest[6], float(rest[8]), tuple(float(v) for v in rest[3:6])))
    return sorted(out, key=lambda l: l[1])


PUBLISH_POSES = r'''
import math, rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
rospy.init_node('pm_test_initialpose')
pub = rospy.Publisher('initialpose', PoseWithCovarianceStamped, queue_size=10)
while pub.get_num_connections() == 0:
    rospy.sleep(0.05)
def pose(x, cov, frame='map'):
    m = PoseWithCovarianceStamped()
    m.header.frame_id = frame
    m.pose.pose.position.x = x
    m.pose.pose.position.y = 2.0
    m.pose.pose.orientation.z, m.pose.pose.orientation.w = math.sin(0.2), math.cos(0.2)
    m.pose.covariance[0], m.pose.covariance[7], m.pose.covariance[35] = cov
    return m
for m in [pose(float('nan'), (0.25, 0.25, 0.07)), pose(1.0, (0.25, -0.25, 0.07)),
          pose(1.0, (0.25, 0.25, 0.0)), pose(1.0, (0.25, 0.25, 0.07), frame='odom'),
          pose(3.5, (0.25, 0.36, 0.07))]:
    pub.publish(m)
    rospy.sleep(0.3)  # the node's queue holds 2, as AMCL's
rospy.sleep(1.0)
'''

SET_MAP = r'''
import math, rospy
from nav_msgs.msg import OccupancyGrid
from nav_msgs.srv import SetMap
rospy.init_node('pm_test_set_map')
g = OccupancyGrid()
g.info.resolution, g.info.width, g.info.height = 0.1, 4, 3
g.info.origin.orientation.w = 1.0
g.data = [100, 0, 0, 100, -1, 0, 0, 100, 100, 100, 100, 100]
def pose(x):
    from geometry_msgs.msg import PoseWithCovarianceStamped
    p = PoseWithCovarianceStamped()
    p.header.frame_id = 'map'
    p.pose.pose.position.x = x
    p.pose.pose.orientation.w = 1.0
    p.pose.covariance[0] = p.pose.covariance[7] = p.pose.covariance[35] = 0.1
    return p
rospy.wait_for_service('set_map', timeout=20)
call = rospy.ServiceProxy('set_map', SetMap)
assert call(g, pose(0.25)).success
assert not call(g, pose(float('nan'))).success
'''

PUBLISH_MAP = r'''
import rospy
from nav_msgs.msg import OccupancyGrid
rospy.init_node('pm_test_map_server')
pub = rospy.Publisher('map', OccupancyGrid, queue_size=1, latch=True)
g = OccupancyGrid()
g.header.frame_id = 'map'
g.info.resolution, g.info.width, g.info.height = 0.05, 2, 2
g.info.origin.orientation.w = 1.0
g.data = [100, 0, 0, 100]
pub.publish(g)
rospy.sleep(3.0)
'''


class NodeThroughRos(MasterTestCase):
    def setUp(self):
        super().setUp()
        self.port_log = os.path.join(self.master.home, 'port.log')

    def start_node(self, *args):
        return super().start_node([NODE, self.port_log, *args])

    def node_output(self):
        return self.log('node.log')

    def port_calls(self, verb=None):
        if not os.path.exists(self.port_log):
            return []
        lines = [l.split() for l in open(self.port_log).read().splitlines()]
        return [l for l in lines if verb is None or l[0] == verb]

    def python(self, script):
        r = self.master.run([sys.executable, '-c', script], timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_bag_scans_reach_the_port_with_tf_at_their_stamps_and_poses_come_back(self):
        self.assertEqual(self.master.run(['rosparam', 'set', '/use_sim_time', 'true']).returncode, 0)
        node = self.start_node(*PARAMS, 'scan:=/base_scan')
        out = os.path.join(self.master.home, 'recorded.txt')
        rec = self.start_client('record_pose.py', out, 'rec.log')
        # Resumed once the node and the recorder are connected to every topic they listen to
        # (a fixed delay after advertising only guesses how long that takes).
        play_bag(self.master, BAG, '-r', '10', '-u', '30')
        self.master.wait_for(lambda: len(self.port_calls('SCAN')) > 0, what='scans')
        stop_process(rec)
        stop_process(node)
        lines = carmen_lines()
        scans = self.port_calls('SCAN')
        start = min(l[1] for l in lines)
        at_least = sum(1 for l in lines if l[1] < start + 29.0)  # rosbag play -u 30, a margin
        self.assertGreaterEqual(len(scans), at_least)
        for s, (ipc, _, odo) in zip(scans, lines):
            self.assertAlmostEqual(float(s[1]), float(ipc), places=9)  # every scan, in order
            for got, want in zip(s[2:5], odo):
                self.assertAlmostEqual(float(got), want, places=9)  # odometry at the stamp
            self.assertEqual(s[5:8], ['0.000000000', '0.000000000', '180'])  # Intel's mounting
        recorded = [l.split() for l in open(out).read().splitlines()]
        poses = [r for r in recorded if r[0] == 'pose']
        tfs = [r for r in recorded if r[0] == 'tf']
        self.assertEqual(len(poses), len(scans))
        for p, (ipc, _, odo) in zip(poses, lines):
            want = compose(OFFSET, odo)
            self.assertAlmostEqual(float(p[1]), float(ipc), places=9)
            for got, w in zip(p[2:5], want):
                self.assertAlmostEqual(float(got), w, places=9)
            self.assertEqual([float(v) for v in p[5:8]], [0.01, 0.02, 0.003])
        self.assertEqual(len(tfs), len(scans))
        for t, (ipc, _, _) in zip(tfs, lines):
            self.assertAlmostEqual(float(t[1]), float(ipc) + 0.1, places=6)  # future-dated
            for got, w in zip(t[2:5], OFFSET):
                self.assertAlmostEqual(float(got), w, places=9)
        last = compose(OFFSET, lines[len(scans) - 1][2])
        saved = self.master.run(['rosparam', 'get', '/pm_localize/initial_pose_x'])
        self.assertAlmostEqual(float(saved.stdout), last[0], places=9)

    def test_malformed_initialpose_is_refused_with_a_log_line(self):
        self.start_node(*PARAMS)
        self.python(PUBLISH_POSES)
        self.master.wait_for(lambda: self.port_calls('SET_POSE'), what='the valid pose')
        out = self.node_output()
        self.assertIn('initialpose refused: the pose is not finite', out)
        self.assertEqual(out.count('initialpose refused: the covariance is not positive definite'),
                         2, out)
        self.assertIn("initialpose refused: frame 'odom', expected the global frame 'map'", out)
        calls = self.port_calls('SET_POSE')
        self.assertEqual(len(calls), 1, calls)
        x, y, th, cxx, cyy, caa = (float(v) for v in calls[0][1:7])
        self.assertEqual((x, y, cxx, cyy), (3.5, 2.0, 0.25, 0.36))
        self.assertAlmostEqual(th, 0.4, places=9)
        self.assertAlmostEqual(caa, 0.07, places=12)

    def test_services_reach_the_port(self):
        self.start_node(*PARAMS)
        r = self.master.run(['rosservice', 'call', '/global_localization'])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.python(SET_MAP)
        self.assertEqual([c[0] for c in self.port_calls()], ['RELOCALISE', 'SET_MAP'])
        self.assertEqual(self.port_calls('SET_MAP')[0][1:], ['4', '3', '0.100000000', '7', '0.250000'])
        self.assertIn("set_map's initial_pose refused: the pose is not finite", self.node_output())

    def test_map_topic_reaches_the_port(self):
        self.start_node('_config:=configs/radish.ini', '_use_map_topic:=true')
        self.python(PUBLISH_MAP)
        self.assertEqual(self.port_calls('SET_MAP'), [['SET_MAP', '2', '2', '0.050000000', '2',
                                                       'no-pose']])

    def test_unknown_parameter_stops_the_node_and_amcls_are_listed(self):
        p = self.master.start([NODE, self.port_log, *PARAMS, '_min_particle:=500'], 'node.log')
        self.assertEqual(p.wait(timeout=30), 2)
        self.assertIn('parameter /pm_localize/min_particle: expected a parameter of '
                      'pm_localize_node or of AMCL (docs/ros.md)', self.node_output())
        self.master.run(['rosparam', 'delete', '/pm_localize/min_particle'])
        self.start_node(*PARAMS, '_min_particles:=500')
        self.assertIn("AMCL's ~min_particles has no pm equivalent and is ignored",
                      self.node_output())


if __name__ == '__main__':
    unittest.main()
