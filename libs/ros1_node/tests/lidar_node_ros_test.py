#!/usr/bin/env python3
"""pm_localize_node with a 3D lidar (issue 25) through a real ROS master (tests/ros
harness): configs/lidar3d.ini's [lidar3d] stage makes the node take sensor_msgs/PointCloud2
sweeps on `points`, each with its per-point times, its mounting from tf at its stamp and
the odometry from tf across it. pm-simulate's VLP-16 run in geb079 (3 s at 1 m/s, 25
people) played with `rosbag play --clock`: every sweep gives a pose, equal to pm-localize's
on the same bag within 1 mm. A scan on `scan` with the lidar config is refused with a log
line, and the node waits for clouds.

The tilting laser (METHOD 5) the same way: pm-simulate's tilting run (3 s at 0.4 m/s) with
its moving laser frame in tf (base_link -> laser at 100 Hz), looked up at each scan's stamp
as the laser's 6-DoF mounting; configs/robvigil.ini's stages without its rawlog labels
(sensor_label, compass_label), which the bag does not have.

Inputs from the environment: PM_NODE, PM_LOCALIZE, PM_LIDAR_RUN and PM_TILTING_RUN
(pm-simulate's output folders, each with run.bag and truth.tum), PM_LIDAR_MAP (geb079's
band), PM_CONFIG (lidar3d.ini), PM_TILTING_CONFIG (robvigil.ini)."""

import math
import os
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.environ['PM_ROS_HARNESS'])
from pm_ros_harness import MasterTestCase, play_bag, stop_process  # noqa: E402

NODE = os.environ['PM_NODE']
PM_LOCALIZE = os.environ['PM_LOCALIZE']
RUN = os.environ['PM_LIDAR_RUN']
TILT_RUN = os.environ['PM_TILTING_RUN']
MAP = os.environ['PM_LIDAR_MAP']
CONFIG = os.environ['PM_CONFIG']
TILT_CONFIG = os.environ['PM_TILTING_CONFIG']


def bag_count(run, topic):
    """A topic's messages in a run's bag, counted by ROS's own rosbag API."""
    import rosbag
    with rosbag.Bag(os.path.join(run, 'run.bag')) as b:
        return b.get_message_count(topic)


def tum(path):
    out = []
    for line in open(path):
        if line.strip() and not line.startswith('#'):
            v = [float(x) for x in line.split()]
            out.append((v[0], v[1], v[2], 2.0 * math.atan2(v[6], v[7])))
    return out


def start_pose(run):
    """The simulator's first true pose, where both pm-localize and the node start (with
    the configs' [tracking] init_sigma_xy_m = 0.2 and init_sigma_theta_deg = 5)."""
    _, x, y, a = tum(os.path.join(run, 'truth.tum'))[0]
    return x, y, a


SCAN = r'''
import rospy
from sensor_msgs.msg import LaserScan
rospy.init_node('pm_test_scan', anonymous=True)
pub = rospy.Publisher('scan', LaserScan, queue_size=10)
while pub.get_num_connections() == 0:
    rospy.rostime.wallsleep(0.05)
for i in range(5):
    m = LaserScan()
    m.header.frame_id = 'base_link'
    m.angle_min, m.angle_max, m.angle_increment = -1.0, 1.0, 0.5
    m.range_min, m.range_max = 0.1, 30.0
    m.ranges = [2.0] * 5
    pub.publish(m)
    rospy.rostime.wallsleep(0.1)
rospy.rostime.wallsleep(1.0)
'''


class LidarNodeThroughRos(MasterTestCase):
    sim_time = True

    def start_node(self, run, config):
        x, y, a = start_pose(run)
        return super().start_node([NODE, f'_config:={config}', f'_map_file:={MAP}',
                                   f'_initial_pose_x:={x!r}', f'_initial_pose_y:={y!r}',
                                   f'_initial_pose_a:={a!r}', '_initial_cov_xx:=0.04',
                                   '_initial_cov_yy:=0.04',
                                   f'_initial_cov_aa:={math.radians(5.0) ** 2!r}'], timeout=60)

    def start_recorder(self, out):
        return self.start_client('record_pose.py', out, 'rec.log')

    def pm_localize(self, run, config):
        out = os.path.join(self.master.home, 'ref.tum')
        r = subprocess.run([PM_LOCALIZE, '--map', MAP, '--log', os.path.join(run, 'run.bag'),
                            '--config', config, '--odom-frame', 'odom',
                            '--init', os.path.join(run, 'truth.tum'), '--out', out, '--quiet'],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        return tum(out)

    def run_bag(self, run, config):
        """The node on a run's bag and pm-localize on the same bag: (poses, reference)."""
        node = self.start_node(run, config)
        out = os.path.join(self.master.home, 'recorded.txt')
        rec = self.start_recorder(out)
        # Half the real rate: a sweep holds ~28,000 points, and on the loaded test machine
        # the node's queue of 10 clouds must never overflow (a dropped cloud is a lost pose).
        play_bag(self.master, os.path.join(run, 'run.bag'), '-r', '0.5', timeout=120)
        time.sleep(2.0)  # the node's queue drains
        stop_process(rec)
        stop_process(node)
        poses = [(float(r[1]), *map(float, r[2:5]))
                 for r in (l.split() for l in open(out).read().splitlines()) if r[0] == 'pose']
        return poses, self.pm_localize(run, config)

    def expect_equal(self, poses, ref, steps, what):
        self.assertEqual(len(ref), steps)
        self.assertEqual(len(poses), steps, self.log('node.log')[-3000:])  # a pose every step
        worst = worst_yaw = 0.0
        for p, r in zip(poses, ref):
            self.assertAlmostEqual(p[0], r[0], places=5)  # the same step
            worst = max(worst, math.hypot(p[1] - r[1], p[2] - r[2]))
            worst_yaw = max(worst_yaw, abs(math.remainder(p[3] - r[3], 2 * math.pi)))
        self.assertLess(worst, 1e-3)
        self.assertLess(worst_yaw, 1e-3)
        self.assertIn(f'localizer steps {steps},', self.log('node.log'))
        print(f'node vs pm-localize, {steps} {what}: max difference {worst:.3g} m, '
              f'{worst_yaw:.3g} rad')

    def test_simulated_lidar_bag_every_sweep_gives_pm_localizes_pose_within_1mm(self):
        poses, ref = self.run_bag(RUN, CONFIG)
        self.expect_equal(poses, ref, bag_count(RUN, '/points'), 'simulated lidar sweeps')

    def test_simulated_tilting_laser_bag_every_scan_gives_pm_localizes_pose_within_1mm(self):
        config = os.path.join(self.master.home, 'tilting.ini')
        with open(TILT_CONFIG) as f, open(config, 'w') as g:
            g.writelines(l for l in f if not l.startswith(('sensor_label', 'compass_label')))
        poses, ref = self.run_bag(TILT_RUN, config)
        self.expect_equal(poses, ref, bag_count(TILT_RUN, '/scan'), 'simulated tilting laser scans')

    def test_a_scan_is_refused_and_the_node_waits_for_clouds(self):
        node = self.start_node(RUN, CONFIG)
        out = os.path.join(self.master.home, 'recorded.txt')
        rec = self.start_recorder(out)
        r = self.master.run([sys.executable, '-c', SCAN], timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.master.wait_for(lambda: 'refused' in self.log('node.log'), timeout=20,
                             what='the node to refuse the scan')
        stop_process(rec)
        self.assertIsNone(node.poll(), self.log('node.log'))  # still up, waiting for clouds
        stop_process(node)
        log = self.log('node.log')
        # Five scans in half a second: one line (throttled), naming both topics.
        self.assertEqual(log.count('refused'), 1, log)
        self.assertIn("scan on /scan refused: the config's [lidar3d] stage takes PointCloud2 "
                      'sweeps on /points', log)
        self.assertNotIn('pose ', open(out).read())  # no step was made


if __name__ == '__main__':
    unittest.main()
