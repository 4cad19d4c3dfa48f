#!/usr/bin/env python3
"""A recorder client: stores every amcl_pose (geometry_msgs/PoseWithCovarianceStamped) and
every GLOBAL -> ODOM transform seen on /tf to OUT_FILE, one line each, until SIGINT:

    record_pose.py OUT_FILE [--global-frame map] [--odom-frame odom] [--topic amcl_pose]

    pose STAMP X Y YAW COV_XX COV_YY COV_YAWYAW     (amcl_pose, the stamp as sec.nsec)
    tf STAMP X Y YAW                                (the transform, stamped as published)
    diag STAMP LEVEL STATE REASON                   (/diagnostics, REASON to the line's end)

The file is written atomically when the recorder stops ("ready" is printed once it has
subscribed, so a test knows when to start the bag)."""

import argparse
import math
import sys
import threading

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseWithCovarianceStamped
from tf2_msgs.msg import TFMessage

from pm_ros_harness import write_lines_atomically  # beside this script


def yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def stamp(t):
    return f'{t.secs}.{t.nsecs:09d}'


def main():
    p = argparse.ArgumentParser()
    p.add_argument('out')
    p.add_argument('--global-frame', default='map')
    p.add_argument('--odom-frame', default='odom')
    p.add_argument('--topic', default='amcl_pose')
    args = p.parse_args(rospy.myargv()[1:])
    lines, lock = [], threading.Lock()

    def on_pose(m):
        c = m.pose.covariance
        o = m.pose.pose
        with lock:
            lines.append(f'pose {stamp(m.header.stamp)} {o.position.x!r} {o.position.y!r} '
                         f'{yaw(o.orientation)!r} {c[0]!r} {c[7]!r} {c[35]!r}')

    def on_tf(m):
        for t in m.transforms:
            if (t.header.frame_id.lstrip('/') == args.global_frame
                    and t.child_frame_id.lstrip('/') == args.odom_frame):
                v = t.transform.translation
                with lock:
                    lines.append(f'tf {stamp(t.header.stamp)} {v.x!r} {v.y!r} '
                                 f'{yaw(t.transform.rotation)!r}')

    def on_diag(m):
        for st in m.status:
            reason = next((kv.value for kv in st.values if kv.key == 'reason'), '')
            with lock:
                lines.append(f'diag {stamp(m.header.stamp)} {st.level} {st.message} {reason}')

    rospy.init_node('pm_pose_recorder', anonymous=True)
    rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag, queue_size=1000)
    rospy.Subscriber(args.topic, PoseWithCovarianceStamped, on_pose, queue_size=10000)
    rospy.Subscriber('/tf', TFMessage, on_tf, queue_size=10000)
    print('ready', flush=True)
    rospy.spin()
    with lock:
        write_lines_atomically(args.out, lines)
    return 0


if __name__ == '__main__':
    sys.exit(main())
