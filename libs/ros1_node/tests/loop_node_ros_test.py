#!/usr/bin/env python3
"""pm_localize_node, the real one (the shell over pm-robot's loop object), through a real
ROS master (tests/ros harness) on the first 600 scans of the Intel bag: played with
`rosbag play --clock` at 10x, every scan gives a pose and the poses equal pm-localize's on
the same bag within 1 mm; then the runtime cases of issue 24 (initialpose after a kidnap,
global_localization from a wrong start, set_map, the map arriving late on `map`, a restart
resuming from the saved pose and one after the robot was moved, a consumer of
map -> base_link at the scan stamps). Inputs from the environment: PM_NODE,
PM_LOCALIZE (the pm-localize executable), PM_INTEL_BAG600, PM_INTEL_MAP, PM_CONFIG.

The whole Intel bag (13,631 scans, 45 min of log: 4.5 min at 10x) is too long for the
suite; docs/ros.md gives the command that runs the first test on it, with PM_INTEL_BAG600
naming the whole bag and PM_SCANS its scan count."""

import math
import os
import re
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.environ['PM_ROS_HARNESS'])
from pm_ros_harness import MasterTestCase, play_bag, stop_process  # noqa: E402

NODE = os.environ['PM_NODE']
PM_LOCALIZE = os.environ['PM_LOCALIZE']
BAG = os.environ['PM_INTEL_BAG600']
MAP = os.environ['PM_INTEL_MAP']
CONFIG = os.environ['PM_CONFIG']
MAP_BUILD = os.environ['PM_MAP_BUILD']
HARNESS = os.environ['PM_ROS_HARNESS']
SCANS = int(os.environ.get('PM_SCANS', '600'))
# Waits that grow with the bag: 600 scans play in 12 s at 10x.
LONG = max(120.0, SCANS / 600 * 120.0)
# pm-localize --init 0,0,0 starts with radish.ini's [tracking] init_sigma_xy_m = 0.2 and
# init_sigma_theta_deg = 5; the node is given the same start as AMCL's initial_pose_*.
START = ['_initial_pose_x:=0.0', '_initial_pose_y:=0.0', '_initial_pose_a:=0.0',
         '_initial_cov_xx:=0.04', '_initial_cov_yy:=0.04',
         f'_initial_cov_aa:={math.radians(5.0) ** 2!r}']


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1],
            math.remainder(a[2] + b[2], 2 * math.pi))


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


def interpolate(samples, t):
    """tf2's value at t between the two samples (stamp, x, y, yaw) around it: translation
    linear, rotation slerped (linear in the yaw for a planar one)."""
    ordered = sorted(samples)
    for a, b in zip(ordered, ordered[1:]):
        if a[0] <= t <= b[0]:
            r = (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
            return (a[1] + r * (b[1] - a[1]), a[2] + r * (b[2] - a[2]),
                    a[3] + r * math.remainder(b[3] - a[3], 2 * math.pi))
    raise AssertionError(f'no map -> odom samples around {t}')


INITIALPOSE = r'''
import math, sys, rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
rospy.init_node('pm_test_initialpose', anonymous=True)
pub = rospy.Publisher('initialpose', PoseWithCovarianceStamped, queue_size=1)
while pub.get_num_connections() == 0:
    rospy.rostime.wallsleep(0.05)
x, y, yaw = (float(v) for v in sys.argv[1:4])
m = PoseWithCovarianceStamped()
m.header.frame_id = 'map'
m.pose.pose.position.x, m.pose.pose.position.y = x, y
m.pose.pose.orientation.z, m.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
m.pose.covariance[0] = m.pose.covariance[7] = 0.01
m.pose.covariance[35] = 0.003
pub.publish(m)
rospy.rostime.wallsleep(1.0)
'''

LAST_POSE = r'''
import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
rospy.init_node('pm_test_last_pose', anonymous=True)
m = rospy.wait_for_message('amcl_pose', PoseWithCovarianceStamped, timeout=20)
print(f'{m.header.stamp.secs}.{m.header.stamp.nsecs:09d}')
'''


def tum(path):
    out = []
    for line in open(path):
        if line.strip() and not line.startswith('#'):
            v = [float(x) for x in line.split()]
            out.append((v[0], v[1], v[2], 2.0 * math.atan2(v[6], v[7])))
    return out


class LoopNodeThroughRos(MasterTestCase):
    sim_time = True

    def start_node(self, *args, log='node.log'):
        return super().start_node([NODE, f'_config:={CONFIG}', 'scan:=/base_scan', *args], log,
                                  timeout=60)

    def start_recorder(self, out):
        return self.start_client('record_pose.py', out, 'rec.log')

    def play(self, *args):
        play_bag(self.master, BAG, *args, timeout=LONG)

    def pm_localize(self, out, *args):
        r = subprocess.run([PM_LOCALIZE, '--map', MAP, '--log', BAG, '--config', CONFIG,
                            '--scan-topic', '/base_scan', '--odom-frame', 'odom', '--out', out,
                            '--quiet', *args], capture_output=True, text=True, timeout=LONG)
        self.assertEqual(r.returncode, 0, r.stderr)
        return tum(out)

    def recorded(self, out):
        rows = [l.split() for l in open(out).read().splitlines()]
        return ([(float(r[1]), *map(float, r[2:5])) for r in rows if r[0] == 'pose'],
                [(float(r[1]), *map(float, r[2:5])) for r in rows if r[0] == 'tf'])

    def diagnostics(self, out):
        return [l.split(maxsplit=4)[1:] for l in open(out).read().splitlines()
                if l.startswith('diag')]

    def run_node(self, name, play_args, *node_args):
        """The node under the master for one stretch of the bag: (poses, diagnostics, log)."""
        node = self.start_node(*node_args, log=f'{name}.log')
        out = os.path.join(self.master.home, f'{name}.txt')
        rec = self.start_recorder(out)
        self.play(*play_args)
        time.sleep(1.5)  # the node's queue drains
        stop_process(rec)
        stop_process(node)
        return self.recorded(out)[0], self.diagnostics(out), self.log(f'{name}.log')

    def reference(self):
        ref = self.pm_localize(os.path.join(self.master.home, 'ref.tum'), '--init', '0,0,0')
        self.assertEqual(len(ref), SCANS)
        return ref

    def near(self, ref, t):
        return min(ref, key=lambda r: abs(r[0] - t))

    def test_intel_bag_every_scan_gives_pm_localizes_pose_within_1mm(self):
        node = self.start_node(f'_map_file:={MAP}', *START)
        out = os.path.join(self.master.home, 'recorded.txt')
        rec = self.start_recorder(out)
        consumed = os.path.join(self.master.home, 'consumer.txt')
        consumer = self.start_client('tf_consumer.py', consumed, 'consumer.log')
        self.play('-r', '10')
        time.sleep(2.0)  # the node's queue drains
        self.master.wait_for(lambda: f'scans {SCANS}\n' in self.log('consumer.log'), timeout=LONG / 2,
                             what='the consumer to look up every scan')
        for p in (consumer, rec, node):
            stop_process(p)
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
        # A consumer of map -> base_link at each scan's stamp: no extrapolation error from the
        # first scan at or after the first map -> odom on (the transform is future-dated by
        # transform_tolerance, as AMCL's: nothing is known in the map before it).
        looked = [l.split(maxsplit=2) if l.startswith('fail') else l.split()
                  for l in open(consumed).read().splitlines()]
        self.assertEqual(len(looked), SCANS)
        before_first_tf = [l for l in looked if float(l[1]) < tfs[0][0] - 1e-9]
        self.assertLessEqual(len(before_first_tf), 3)  # 0.1 s of Intel's scans
        for l in before_first_tf:
            self.assertRegex(l[2], 'extrapolation .*into the past')
        after = looked[len(before_first_tf):]
        self.assertEqual([l for l in after if l[0] != 'ok'], [])
        # What it gets is tf's interpolation of map -> odom between the samples around the
        # stamp (the previous scans' stamp + 0.1 s and this one's) composed with odom ->
        # base_link at the stamp (published pose = map -> odom (+) odometry): computed here
        # from the recorded transforms, to 1e-6.
        gap = 0.0
        for l, p in zip(after, poses[len(before_first_tf):]):
            self.assertAlmostEqual(float(l[1]), p[0], places=6)
            own = next(t for t in tfs if abs(t[0] - (p[0] + 0.1)) < 1e-6)
            odom = compose(inverse(own[1:]), p[1:])
            want = compose(interpolate(tfs, p[0]), odom)
            for got, w in zip(l[2:5], want):
                self.assertAlmostEqual(float(got), w, places=6)
            gap = max(gap, math.hypot(float(l[2]) - p[1], float(l[3]) - p[2]))
        print(f'consumer: map -> base_link at {len(after)} scan stamps, '
              f'{len(before_first_tf)} before the first map -> odom; '
              f'largest gap to amcl_pose {gap:.3g} m (tf interpolating across a correction)')

    def test_restart_resumes_from_the_saved_pose_and_checks_it_after_the_robot_was_moved(self):
        ref = self.reference()
        first, _, _ = self.run_node('first', ['-r', '10', '-u', '40'], f'_map_file:={MAP}', *START)
        self.assertGreater(len(first), 150)
        saved = float(self.master.run(['rosparam', 'get', '/pm_localize/initial_pose_x']).stdout)
        self.assertAlmostEqual(saved, first[-1][1], places=9)  # written back on shutdown
        # Restarted under the same master without a start pose: the one written back is the
        # start, matched first, and fits (the bag goes on where it stopped).
        again, _, log = self.run_node('again', ['-r', '10', '-s', '40', '-u', '20'],
                                      f'_map_file:={MAP}')
        self.assertIn('starting from the pose restored', log)
        r = self.near(ref, again[0][0])
        self.assertAlmostEqual(r[0], again[0][0], places=5)
        self.assertLess(math.hypot(again[0][1] - r[1], again[0][2] - r[2]), 0.1)
        # Restarted after the robot was moved while off: the bag goes on 40 s later, several
        # metres away. The first scan fits the restored pose poorly: no pose for it,
        # INITIALISING with the reason, Initial Position Computation seeded with it.
        restored = float(self.master.run(['rosparam', 'get', '/pm_localize/initial_pose_x']).stdout)
        moved, diag, log = self.run_node('moved', ['-r', '10', '-s', '100', '-u', '18'],
                                         f'_map_file:={MAP}')
        r = self.near(ref, float(diag[0][0]))
        self.assertGreater(abs(restored - r[1]), 1.0)  # moved, by the reference
        last = moved[-1]
        r_last = self.near(ref, last[0])
        err = math.hypot(last[1] - r_last[1], last[2] - r_last[2])
        print(f'moved: restored x {restored:.2f}, the robot at x {r[1]:.2f}; {len(moved)} poses '
              f'after Initial Position Computation, the last {err:.3f} m from pm-localize\'s')
        self.assertTrue(diag, log)
        self.assertEqual(diag[0][1:3], ['1', 'INITIALISING'])  # WARN
        self.assertIn('the restored pose fits the scan poorly', diag[0][3])
        self.assertLess(float(diag[0][0]), moved[0][0])  # no pose for the first scan
        self.assertLess(err, 0.3)  # found again: the tracking targets' maximum error

    def test_map_arriving_after_the_node_then_set_map_to_a_second_map(self):
        ref = self.reference()
        yaml = os.path.join(self.master.home, 'intel.yaml')
        r = subprocess.run([MAP_BUILD, MAP, '--ros-yaml', yaml], capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        node = self.start_node('_use_map_topic:=true', *START)
        out = os.path.join(self.master.home, 'recorded.txt')
        rec = self.start_recorder(out)
        self.play('-r', '10', '-u', '1')  # before any map: the scans are dropped
        self.master.wait_for(lambda: 'no map yet' in self.log('node.log'), what='the drop line')
        server = self.start_client('publish_map.py', yaml, 'map_server.log')
        self.master.wait_for(lambda: 'planar laser stage' in self.log('node.log'), timeout=60,
                             what='the node to open the loop on the received map')
        self.play('-r', '10', '-s', '1', '-u', '25')
        # A second map of the site, its origin 10 m further in x, with the pose on it.
        time.sleep(1.5)
        last = self.recorded_so_far(rec, out)[-1]
        r = self.master.run([sys.executable, os.path.join(HARNESS, 'publish_map.py'), yaml,
                             '--shift', '10,0', '--set-map', f'{last[1] + 10},{last[2]},{last[3]}'],
                            timeout=120)
        self.assertIn('set_map accepted', r.stdout, r.stderr)
        rec = self.start_recorder(out + '.2')
        self.play('-r', '10', '-s', '26', '-u', '20')
        time.sleep(1.5)
        for p in (rec, server, node):
            stop_process(p)
        first, _ = self.recorded(out)
        second, _ = self.recorded(out + '.2')
        second = [p for p in second if p[0] > last[0]]  # not amcl_pose's latched last one
        self.assertIn('tracking from the pose given', self.log('node.log'))
        self.assertGreater(len(first), 100)
        self.assertGreater(len(second), 80)
        self.assertGreater(first[0][0], ref[4][0])  # nothing for the scans before the map
        worst = max(math.hypot(p[1] - self.near(ref, p[0])[1], p[2] - self.near(ref, p[0])[2])
                    for p in first)
        shifted = max(math.hypot(p[1] - 10 - self.near(ref, p[0])[1],
                                 p[2] - self.near(ref, p[0])[2]) for p in second)
        print(f'map from the topic: {len(first)} poses, {worst:.3f} m from pm-localize on the '
              f'.pmmap; after set_map (+10 m): {len(second)} poses, {shifted:.3f} m')
        # The received map is the .pmmap's grid exported and read back (the same cells, a
        # field built from them), not the .pmmap itself: the same track within 5 cm.
        self.assertLess(worst, 0.05)
        self.assertLess(shifted, 0.05)

    def test_global_localization_from_a_wrong_start_and_initialpose_after_a_kidnap(self):
        ref = self.reference()
        node = self.start_node(f'_map_file:={MAP}', *START)
        out = os.path.join(self.master.home, 'recorded.txt')
        rec = self.start_recorder(out)
        self.play('-r', '10', '-u', '20')

        def ref_now():  # pm-localize's pose at the node's last scan
            r = self.master.run([sys.executable, '-c', LAST_POSE], timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            return self.near(ref, float(r.stdout))

        def set_pose(x, y, yaw):
            r = self.master.run([sys.executable, '-c', INITIALPOSE, str(x), str(y), str(yaw)],
                                timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.master.wait_for(lambda: self.log('node.log').count('pose set by command') >= set_pose.n + 1,
                                 what='the node to take the pose')
            set_pose.n += 1
        set_pose.n = 0
        # A wrong start (5 m off and turned), then global_localization: found again.
        r = ref_now()
        set_pose(r[1] + 5.0, r[2] - 3.0, r[3] + 2.0)
        self.assertEqual(self.master.run(['rosservice', 'call', '/global_localization']).returncode, 0)
        t_global = r[0]
        self.play('-r', '10', '-s', '20', '-u', '30')
        # A kidnap (the belief carried 4 m away), then the robot put back with initialpose.
        r = ref_now()
        t_found = r[0]
        set_pose(r[1] - 4.0, r[2] + 1.0, r[3])
        self.play('-r', '10', '-s', '50', '-u', '3')
        r = ref_now()
        t_back = r[0]
        set_pose(r[1], r[2], r[3])
        self.play('-r', '10', '-s', '53', '-u', '10')
        time.sleep(1.5)
        stop_process(rec)
        stop_process(node)
        poses, _ = self.recorded(out)
        err = [(p[0], math.hypot(p[1] - self.near(ref, p[0])[1], p[2] - self.near(ref, p[0])[2]))
               for p in poses]
        during = [e for t, e in err if t_found < t <= t_back]
        back = [e for t, e in err if t > t_back]
        found = [e for t, e in err if t_global < t <= t_found]
        self.assertTrue(found)
        print(f'global_localization: {len(found)} poses after it, {t_found - t_global:.0f} s later '
              f'{found[-1]:.3f} m from pm-localize; kidnapped: '
              f'{len(during)} poses, up to {max(during, default=0):.2f} m off; put back: '
              f'{len(back)} poses, the largest error {max(back, default=0):.3f} m')
        self.assertIn('global localisation by command', self.log('node.log'))
        self.assertLess(found[-1], 0.3)  # found again: the tracking targets' maximum error
        self.assertGreater(max(during), 1.0)  # the kidnap was one
        self.assertGreater(len(back), 40)
        self.assertLess(max(back), 0.05)

    def test_the_installed_launch_file_starts_the_node(self):
        prefix = os.path.join(self.master.home, 'prefix')
        r = subprocess.run(['cmake', '--install', os.environ['PM_BUILD_DIR'], '--prefix', prefix,
                            '--component', 'ros'], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        env = dict(self.master.env, ROS_PACKAGE_PATH=os.path.join(prefix, 'share'),
                   CMAKE_PREFIX_PATH=prefix)
        out = open(os.path.join(self.master.home, 'launch.log'), 'w')
        launch = subprocess.Popen(['roslaunch', 'pm_localize', 'pm_localize.launch',
                                   f'map_file:={MAP}', f'config:={CONFIG}', 'scan:=/base_scan'],
                                  env=env, stdout=out, stderr=subprocess.STDOUT,
                                  stdin=subprocess.DEVNULL, start_new_session=True)
        self.procs.append(launch)
        self.master.wait_for(lambda: '/global_localization' in self.master.services()
                             or launch.poll() is not None, timeout=60,
                             what='the launched node to advertise its services')
        self.assertIsNone(launch.poll(), self.log('launch.log'))
        self.master.wait_for(lambda: 'planar laser stage' in self.log('launch.log'),
                             what='the loop to open')
        # The process roslaunch started is the installed executable.
        pid = re.search(r'process\[pm_localize-1\]: started with pid \[(\d+)\]',
                        self.log('launch.log')).group(1)
        self.assertEqual(os.readlink(f'/proc/{pid}/exe'),
                         os.path.join(prefix, 'lib', 'pm_localize', 'pm_localize_node'))

    def recorded_so_far(self, rec, out):
        stop_process(rec)
        return self.recorded(out)[0]


if __name__ == '__main__':
    unittest.main()
