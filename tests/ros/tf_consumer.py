#!/usr/bin/env python3
"""A tf consumer as the navigation stack is one: for every scan on SCAN_TOPIC it looks up
GLOBAL -> BASE at the scan's stamp (waiting up to --timeout for it, as a costmap does) and
writes one line per scan to OUT_FILE when it stops (SIGINT):

    tf_consumer.py OUT_FILE [--scan /base_scan] [--global-frame map] [--base-frame base_link]

    ok STAMP X Y YAW        the transform at the stamp
    fail STAMP WHY          tf2's exception (an extrapolation error, a missing frame)

"ready" is printed once it has subscribed, and "scans N" after each scan.

With the transform future-dated (AMCL's and pm_localize_node's map -> odom at the scan's
stamp + transform_tolerance), the scans before the first published map -> odom fail as an
extrapolation into the past: no transform to the map exists that early."""

import argparse
import math
import sys
import threading
import time

import rospy
import tf2_ros
from sensor_msgs.msg import LaserScan

from pm_ros_harness import write_lines_atomically  # beside this script


def yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def main():
    p = argparse.ArgumentParser()
    p.add_argument('out')
    p.add_argument('--scan', default='/base_scan')
    p.add_argument('--global-frame', default='map')
    p.add_argument('--base-frame', default='base_link')
    p.add_argument('--timeout', type=float, default=1.0)
    args = p.parse_args(rospy.myargv()[1:])
    rospy.init_node('pm_tf_consumer', anonymous=True)
    buf = tf2_ros.Buffer(rospy.Duration(60.0))
    tf2_ros.TransformListener(buf)
    lines, lock = [], threading.Lock()

    def on_scan(m):
        s = m.header.stamp
        stamp = f'{s.secs}.{s.nsecs:09d}'
        # The wait on the wall clock: under `rosbag play --clock` the ROS clock stops with
        # the bag, and tf2_ros's own timeout sleeps on it.
        deadline = time.monotonic() + args.timeout
        while (not buf.can_transform(args.global_frame, args.base_frame, s)
               and time.monotonic() < deadline):
            time.sleep(0.002)
        try:
            t = buf.lookup_transform(args.global_frame, args.base_frame, s)
            v = t.transform.translation
            line = f'ok {stamp} {v.x!r} {v.y!r} {yaw(t.transform.rotation)!r}'
        except (tf2_ros.LookupException, tf2_ros.ExtrapolationException,
                tf2_ros.ConnectivityException) as e:
            line = f'fail {stamp} {type(e).__name__}: {e}'.replace('\n', ' ')
        with lock:
            lines.append(line)
            print(f'scans {len(lines)}', flush=True)  # how far it is, for a test to wait on

    rospy.Subscriber(args.scan, LaserScan, on_scan, queue_size=10000)
    print('ready', flush=True)
    rospy.spin()
    with lock:
        write_lines_atomically(args.out, lines)
    return 0


if __name__ == '__main__':
    sys.exit(main())
