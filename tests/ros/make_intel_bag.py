#!/usr/bin/env python3
"""Writes the Intel CARMEN log as a ROS 1 bag with Debian's own rosbag Python API (the
writer ROS itself uses), for the tests that play it through a real master:

    make_intel_bag.py RADISH_DIR/intel.clf.bz2 OUT.bag [SCANS]

(SCANS: only the first SCANS lines, for the node's tests against pm-localize.)

The values are those of scripts/make-test-bags.py (the rosbags-written test bags), so
pm-localize reads the same scans and odometry from both: one FLASER line gives a /tf
message odom -> base_link (the line's odometry pose) and then a sensor_msgs/LaserScan on
/base_scan in frame `laser`, both stamped with the line's ipc time and written at its
logger time (both split exactly from the decimal text); the mounting base_link -> laser,
between(robot pose, laser pose), is one latched /tf_static message, as Intel's mounting is
the same on every line. There is no /odom topic: AMCL and the node take odometry from tf.
The lines are written in logger-time order (a stable sort): 631 of Intel's FLASER lines go
back in time, a live recording stores messages as they arrive, and `rosbag play` plays
them in time order, so sorted the storage order (pm-localize's) and the play order (the
node's) are the same.
"""

import bz2
import math
import os
import sys

import genpy
import rosbag
from geometry_msgs.msg import Quaternion, TransformStamped
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage


def split_time(text):
    """'976052857.337530' -> (976052857, 337530000), exactly (no float on the way)."""
    whole, _, frac = text.partition('.')
    return int(whole), int((frac + '000000000')[:9])


def wrap(a):
    a = math.remainder(a, 2.0 * math.pi)
    return a + 2.0 * math.pi if a <= -math.pi else a


def between(a, b):
    """pm/common/pose.hpp's between(), operation for operation."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return (c * dx + s * dy, -s * dx + c * dy, wrap(b[2] - a[2]))


def geometry(n, params):
    """(angle_min, angle_increment, range_max) as pm::io::flaserGeometry decides them."""
    spans = n - 1 if n % 2 == 1 else n
    start, step = -0.5 * math.pi, math.pi / spans
    res = float(params.get('laser_front_laser_resolution', 0) or 0)
    fov = float(params.get('laser_front_laser_fov', 0) or 0)
    if res > 0:
        step = res * math.pi / 180.0
    elif fov > 0:
        step = (fov * math.pi / 180.0) / spans
    if res > 0 or fov > 0:
        start = -0.5 * step * spans
    mx = float(params.get('robot_front_laser_max', 0) or 0)
    return start, step, mx if mx > 0 else 81.0


def read_flaser(path):
    params, lasers = {}, []
    with bz2.open(path, 'rt') as f:
        for line in f:
            tok = line.split()
            if not tok:
                continue
            if tok[0] == 'PARAM' and len(tok) >= 3:
                params[tok[1]] = tok[2]
            elif tok[0] == 'FLASER':
                n = int(tok[1])
                rest = tok[2 + n:]
                lasers.append(dict(ranges=[float(v) for v in tok[2:2 + n]],
                                   laser=tuple(float(v) for v in rest[0:3]),
                                   robot=tuple(float(v) for v in rest[3:6]),
                                   ipc=rest[6], logger=rest[8], geometry=geometry(n, params)))
    return lasers


def quat(yaw):
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def transform(stamp, parent, child, x, y, yaw):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y = x, y
    t.transform.rotation = quat(yaw)
    return t


def scan(stamp, laser):
    start, step, mx = laser['geometry']
    n = len(laser['ranges'])
    m = LaserScan()
    m.header.stamp = stamp
    m.header.frame_id = 'laser'
    m.angle_min = start
    m.angle_increment = step
    m.angle_max = start + step * (n - 1)
    m.range_min = 0.0
    m.range_max = mx
    m.ranges = laser['ranges']
    return m


def main():
    src, out = sys.argv[1], sys.argv[2]
    lasers = sorted(read_flaser(src), key=lambda l: split_time(l['logger']))
    if len(sys.argv) > 3:
        lasers = lasers[:int(sys.argv[3])]
    mounts = {between(l['robot'], l['laser']) for l in lasers}
    if len(mounts) != 1:
        raise SystemExit(f'{src}: the mounting varies between lines; expected one (Intel)')
    mount = mounts.pop()
    tmp = out + '.tmp'
    with rosbag.Bag(tmp, 'w') as bag:
        first = genpy.Time(*split_time(lasers[0]['ipc']))
        static = TFMessage([transform(first, 'base_link', 'laser', *mount)])
        latched = {'topic': '/tf_static', 'type': static._type, 'md5sum': static._md5sum,
                   'message_definition': static._full_text, 'latching': '1'}
        bag.write('/tf_static', static, genpy.Time(*split_time(lasers[0]['logger'])),
                  connection_header=latched)
        for l in lasers:
            stamp = genpy.Time(*split_time(l['ipc']))
            t = genpy.Time(*split_time(l['logger']))
            bag.write('/tf', TFMessage([transform(stamp, 'odom', 'base_link', *l['robot'])]), t)
            bag.write('/base_scan', scan(stamp, l), t)
    os.replace(tmp, out)
    print(f'{out}: {len(lasers)} laser lines')


if __name__ == '__main__':
    main()
