#!/usr/bin/env python3
"""Writes the ROS bags the rosbag tests read, with the `rosbags` package (an independent
writer: pure Python, from PyPI), never with this project's own code.

    make-test-bags.py OUT_DIR RADISH_DIR

OUT_DIR/unit/     small bags with known values (one of each container and compression),
                  a tilting laser's joint in /tf on time, late and out of order, a 3D
                  lidar's PointCloud2 in the Ouster layout, and the bad inputs (no laser topic, a /scan of the wrong type, a scan
                  frame that tf does not link to base_link)
OUT_DIR/radish/   the Intel and FR079 CARMEN logs as ROS 2 (sqlite3, MCAP) and ROS 1 bags
OUT_DIR/long/     a generated drive as long as the Intel log (13,631 scans) and ten times
                  as long, as ROS 1 (lz4) and ROS 2 MCAP (zstd) and sqlite3 bags: the
                  flat-memory test of the streamed readers (libs/replay/tests)

CARMEN -> ROS mapping (docs/ros.md): one laser line gives, in this order, a /tf message
odom -> base_link and a nav_msgs/Odometry on /odom (both the line's odometry pose), then
a sensor_msgs/LaserScan on /scan in frame `laser`. Header stamps are the line's ipc time,
the bag (receive) time is its logger time, both split exactly from the decimal text. The
mounting base_link -> laser is between(robot pose, laser pose) of the line: one
/tf_static message when every line gives the same value (Intel), else one /tf message per
line just before its scan (FR079's laser poses are printed to 6 decimals, so the mounting
they give varies in the last digits). ODOM lines are not written: pm-localize replays the
odometry of the laser lines, so the bag carries exactly what the CARMEN replay uses.
"""

import bz2
import math
import shutil
import sys
from pathlib import Path

import numpy as np
from lz4.frame import compress as lz4_frame_compress
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

ROS2 = get_typestore(Stores.ROS2_HUMBLE)
ROS1 = get_typestore(Stores.ROS1_NOETIC)
# rosbags' ROS 1 store has no tf2_msgs: register it from its ROS 1 definition
ROS1.register(get_types_from_msg('geometry_msgs/TransformStamped[] transforms',
                                 'tf2_msgs/msg/TFMessage'))

SCAN = 'sensor_msgs/msg/LaserScan'
ODOM = 'nav_msgs/msg/Odometry'
IMU = 'sensor_msgs/msg/Imu'
TF = 'tf2_msgs/msg/TFMessage'
STRING = 'std_msgs/msg/String'


# ---- one writer interface over the three containers ---------------------------------

class Bag:
    """kind: 'db3', 'mcap', 'mcap-zstd', 'mcap-lz4' (ROS 2 folders) or 'ros1', 'ros1-bz2',
    'ros1-lz4'."""

    def __init__(self, path, kind):
        self.kind = kind
        self.ros1 = kind.startswith('ros1')
        self.store = ROS1 if self.ros1 else ROS2
        self.conns = {}
        if self.ros1:
            self.w = Writer1(path)
            if kind != 'ros1':
                fmt = Writer1.CompressionFormat.BZ2 if kind.endswith('bz2') else Writer1.CompressionFormat.LZ4
                self.w.set_compression(fmt)
        else:
            plugin = StoragePlugin.SQLITE3 if kind == 'db3' else StoragePlugin.MCAP
            self.w = Writer2(path, version=9, storage_plugin=plugin)
            if kind == 'mcap-zstd':
                self.w.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        self.w.open()
        if kind == 'mcap-lz4':
            # rosbags writes zstd chunks only; its MCAP writer compresses each chunk with
            # one function, here the lz4 frame compressor (MCAP's "lz4" is an lz4 frame)
            self.w.storage.compression = 'lz4'
            self.w.storage.compressor = lz4_frame_compress

    def write(self, topic, msgtype, msg, t_ns):
        if topic not in self.conns:
            self.conns[topic] = self.w.add_connection(topic, msgtype, typestore=self.store)
        data = (self.store.serialize_ros1(msg, msgtype) if self.ros1
                else self.store.serialize_cdr(msg, msgtype))
        self.w.write(self.conns[topic], t_ns, bytes(data))

    def close(self):
        self.w.close()


def T(store):
    return store.types


def stamp(store, sec, nsec):
    return T(store)['builtin_interfaces/msg/Time'](sec=sec, nanosec=nsec)


def header(store, sec, nsec, frame):
    H = T(store)['std_msgs/msg/Header']
    if store is ROS1:
        return H(seq=0, stamp=stamp(store, sec, nsec), frame_id=frame)
    return H(stamp=stamp(store, sec, nsec), frame_id=frame)


def quat_yaw(store, yaw):
    return T(store)['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def transform(store, sec, nsec, parent, child, x, y, z, q):
    t = T(store)
    return t['geometry_msgs/msg/TransformStamped'](
        header=header(store, sec, nsec, parent), child_frame_id=child,
        transform=t['geometry_msgs/msg/Transform'](
            translation=t['geometry_msgs/msg/Vector3'](x=x, y=y, z=z), rotation=q))


def tf_msg(store, transforms):
    return T(store)[TF](transforms=transforms)


def odometry(store, sec, nsec, x, y, yaw):
    t = T(store)
    pose = t['geometry_msgs/msg/PoseWithCovariance'](
        pose=t['geometry_msgs/msg/Pose'](position=t['geometry_msgs/msg/Point'](x=x, y=y, z=0.0),
                                         orientation=quat_yaw(store, yaw)),
        covariance=np.zeros(36, dtype=np.float64))
    twist = t['geometry_msgs/msg/TwistWithCovariance'](
        twist=t['geometry_msgs/msg/Twist'](linear=t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0),
                                           angular=t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)),
        covariance=np.zeros(36, dtype=np.float64))
    return t[ODOM](header=header(store, sec, nsec, 'odom'), child_frame_id='base_link', pose=pose,
                   twist=twist)


def laser_scan(store, sec, nsec, frame, angle_min, angle_inc, n, range_min, range_max, ranges,
               intensities=()):
    return T(store)[SCAN](
        header=header(store, sec, nsec, frame), angle_min=angle_min,
        angle_max=angle_min + angle_inc * (n - 1), angle_increment=angle_inc, time_increment=0.0,
        scan_time=0.0, range_min=range_min, range_max=range_max,
        ranges=np.array(ranges, dtype=np.float32), intensities=np.array(intensities, dtype=np.float32))


def imu(store, sec, nsec, yaw, has_orientation=True):
    t = T(store)
    cov = np.zeros(9, dtype=np.float64)
    if not has_orientation:
        cov[0] = -1.0
    zero = t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)
    return t[IMU](header=header(store, sec, nsec, 'imu'), orientation=quat_yaw(store, yaw),
                  orientation_covariance=cov, angular_velocity=zero,
                  angular_velocity_covariance=np.zeros(9, dtype=np.float64),
                  linear_acceleration=zero,
                  linear_acceleration_covariance=np.zeros(9, dtype=np.float64))


def open_bag(out, name, kind):
    """A ROS 2 bag is a folder; a ROS 1 bag a file. Returns (writer, path of the bag)."""
    path = out / (name + '.bag' if kind.startswith('ros1') else name)
    return Bag(path, kind), path


# ---- the unit bags: known values (the C++ test states the same numbers) --------------

KINDS = ['db3', 'mcap', 'mcap-zstd', 'mcap-lz4', 'ros1', 'ros1-bz2', 'ros1-lz4']


def write_known(out, kind):
    b, _ = open_bag(out, 'known-' + kind, kind)
    s = b.store
    # static mounting base_link -> laser: (0.25, -0.1, 0.3), yaw 0.5 rad
    b.write('/tf_static', TF, tf_msg(s, [transform(s, 100, 0, 'base_link', 'laser', 0.25, -0.1, 0.3,
                                                   quat_yaw(s, 0.5))]), 100_000_000_000)
    for k in range(3):
        sec, nsec = 100 + k, 250_000_000
        t_ns = sec * 1_000_000_000 + nsec + 1_000  # received 1 us after the stamp
        b.write('/tf', TF, tf_msg(s, [transform(s, sec, nsec, 'odom', 'base_link', 1.0 + k, 2.0, 0.0,
                                                quat_yaw(s, 0.1 * k))]), t_ns)
        b.write('/odom', ODOM, odometry(s, sec, nsec, 1.0 + k, 2.0, 0.1 * k), t_ns)
        b.write('/imu', IMU, imu(s, sec, nsec, -0.3 * k, has_orientation=k != 1), t_ns)
        b.write('/scan', SCAN, laser_scan(s, sec, nsec, 'laser', -1.5, 0.75, 5, 0.1, 30.0,
                                          [1.0 + k, 2.5, float('nan'), 30.0, 4.25],
                                          [10.0, 20.0, 30.0, 40.0, 50.0]), t_ns + 2_000)
    b.close()


def write_bad(out, kind):
    # no laser topic at all
    b, _ = open_bag(out, 'nolaser-' + kind, kind)
    s = b.store
    b.write('/odom', ODOM, odometry(s, 5, 0, 0.0, 0.0, 0.0), 5_000_000_000)
    b.write('/tf', TF, tf_msg(s, [transform(s, 5, 0, 'odom', 'base_link', 0.0, 0.0, 0.0, quat_yaw(s, 0.0))]),
            5_000_000_000)
    b.close()
    # /scan of another type
    b, _ = open_bag(out, 'wrongtype-' + kind, kind)
    s = b.store
    b.write('/scan', STRING, T(s)[STRING](data='not a scan'), 5_000_000_000)
    b.close()
    # a scan whose frame tf does not link to base_link
    b, _ = open_bag(out, 'notf-' + kind, kind)
    s = b.store
    b.write('/tf_static', TF, tf_msg(s, [transform(s, 5, 0, 'base_link', 'camera', 0.0, 0.0, 0.0,
                                                   quat_yaw(s, 0.0))]), 5_000_000_000)
    b.write('/odom', ODOM, odometry(s, 5, 0, 0.0, 0.0, 0.0), 5_000_000_000)
    b.write('/scan', SCAN, laser_scan(s, 5, 0, 'laser', -1.0, 1.0, 3, 0.0, 10.0, [1.0, 1.0, 1.0]),
            5_000_000_000)
    b.close()


# ---- the Radish logs ----------------------------------------------------------------

def split_time(text):
    """'976052857.337530' -> (976052857, 337530000), exactly (no float on the way)."""
    whole, _, frac = text.partition('.')
    frac = (frac + '000000000')[:9]
    return int(whole), int(frac)


def wrap(a):
    a = math.remainder(a, 2.0 * math.pi)
    if a <= -math.pi:
        a += 2.0 * math.pi
    return a


def between(a, b):
    """pm/common/pose.hpp's between(), operation for operation (so the mounting is the
    same double the CARMEN reader computes)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return (c * dx + s * dy, -s * dx + c * dy, wrap(b[2] - a[2]))


def read_carmen(path):
    """FLASER lines and the PARAMs before them, as pm::io's CARMEN reader reads them."""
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
                ranges = [float(v) for v in tok[2:2 + n]]
                rest = tok[2 + n:]
                laser = tuple(float(v) for v in rest[0:3])
                robot = tuple(float(v) for v in rest[3:6])
                lasers.append(dict(ranges=ranges, laser=laser, robot=robot, ipc=rest[6],
                                   logger=rest[8], geometry=geometry(n, params)))
    return lasers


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


def write_radish(lasers, out, name, kind):
    b, path = open_bag(out, name, kind)
    s = b.store
    mounts = [between(l['robot'], l['laser']) for l in lasers]
    static = all(m == mounts[0] for m in mounts)

    def mount_tf(sec, nsec, m):
        return transform(s, sec, nsec, 'base_link', 'laser', m[0], m[1], 0.0, quat_yaw(s, m[2]))

    if static:
        sec, nsec = split_time(lasers[0]['ipc'])
        lsec, lnsec = split_time(lasers[0]["logger"])
        b.write("/tf_static", TF, tf_msg(s, [mount_tf(sec, nsec, mounts[0])]),
                lsec * 1_000_000_000 + lnsec)
    for l, m in zip(lasers, mounts):
        sec, nsec = split_time(l['ipc'])
        lsec, lnsec = split_time(l['logger'])
        t_ns = lsec * 1_000_000_000 + lnsec
        x, y, th = l['robot']
        odo_tf = transform(s, sec, nsec, 'odom', 'base_link', x, y, 0.0, quat_yaw(s, th))
        b.write('/tf', TF, tf_msg(s, [odo_tf] if static else [odo_tf, mount_tf(sec, nsec, m)]), t_ns)
        b.write('/odom', ODOM, odometry(s, sec, nsec, x, y, th), t_ns)
        start, step, mx = l['geometry']
        b.write('/scan', SCAN, laser_scan(s, sec, nsec, 'laser', start, step, len(l['ranges']), 0.0, mx,
                                          l['ranges']), t_ns)
    b.close()
    return path


# ---- the tilting laser through tf: a joint's transforms on time, late, out of order ----

TILT_T0 = 200  # s


def tilt_deg(t_ns):
    """The servo's triangle wave: -50 deg at 200 s, 0 deg at 201 s, -50 at 202 s, ...
    (50 deg/s); its turns fall on joint samples, so interpolating them is exact."""
    phase = ((t_ns - TILT_T0 * 1_000_000_000) % 2_000_000_000) / 1e9
    return -50.0 + 50.0 * (phase if phase <= 1.0 else 2.0 - phase)


def quat_pitch(store, pitch):
    return T(store)['geometry_msgs/msg/Quaternion'](x=0.0, y=math.sin(pitch / 2), z=0.0,
                                                    w=math.cos(pitch / 2))


def write_tilt(out, kind, variant):
    """base_link -> tilt_base (static, (0.1, 0, 0.5)) -> tilt_link (the joint: a pitch,
    /tf at 200 Hz) -> laser (static, (0.05, 0, 0.02)); a 5-beam /scan at 40 Hz stamped
    12.5 ms past a joint sample. variant: 'ontime' (joint received 0.1 ms after its
    stamp), 'late' (30 ms after), 'shuffled' (30 ms late, each pair recorded in reverse)."""
    b, path = open_bag(out, 'tilt-' + variant + '-' + kind, kind)
    s = b.store
    msgs = [('/tf_static', TF, tf_msg(s, [
        transform(s, TILT_T0, 0, 'base_link', 'tilt_base', 0.1, 0.0, 0.5, quat_yaw(s, 0.0)),
        transform(s, TILT_T0, 0, 'tilt_link', 'laser', 0.05, 0.0, 0.02, quat_yaw(s, 0.0))]),
        TILT_T0 * 1_000_000_000)]
    delay = 100_000 if variant == 'ontime' else 30_000_000
    for k in range(4 * 200 + 1):
        st = TILT_T0 * 1_000_000_000 + k * 5_000_000
        rec = st + delay + (5_000_000 * (1 if k % 2 == 0 else -1) if variant == 'shuffled' else 0)
        q = quat_pitch(s, math.radians(tilt_deg(st)))
        msgs.append(('/tf', TF, tf_msg(s, [transform(s, st // 1_000_000_000, st % 1_000_000_000,
                                                     'tilt_base', 'tilt_link', 0.0, 0.0, 0.0, q)]), rec))
    for j in range(159):
        st = TILT_T0 * 1_000_000_000 + 12_500_000 + j * 25_000_000
        sec, nsec = st // 1_000_000_000, st % 1_000_000_000
        msgs.append(('/odom', ODOM, odometry(s, sec, nsec, 0.01 * j, 0.0, 0.0), st + 1_000_000))
        msgs.append(('/scan', SCAN, laser_scan(s, sec, nsec, 'laser', -1.0, 0.5, 5, 0.1, 30.0,
                                               [3.0, 3.5, 4.0, 4.5, 5.0]), st + 1_000_000))
    for topic, typ, msg, rec in sorted(msgs, key=lambda m: m[3]):
        b.write(topic, typ, msg, rec)
    b.close()
    return path


# ---- a 3D lidar's PointCloud2 as an Ouster driver writes it ---------------------------

CLOUD = 'sensor_msgs/msg/PointCloud2'


def point_cloud(store, sec, nsec, frame, points):
    """points: (x, y, z, t_ns, ring) rows, laid out as the Ouster driver does: x, y, z
    float32, 4 bytes of padding, intensity float32, t uint32 (ns after the stamp), ring
    uint16, then padding to 32 bytes a point; one NaN point (no return)."""
    t = T(store)
    PF = t['sensor_msgs/msg/PointField']
    fields = [PF(name='x', offset=0, datatype=7, count=1), PF(name='y', offset=4, datatype=7, count=1),
              PF(name='z', offset=8, datatype=7, count=1),
              PF(name='intensity', offset=16, datatype=7, count=1),
              PF(name='t', offset=20, datatype=6, count=1), PF(name='ring', offset=24, datatype=4, count=1)]
    rec = np.zeros(len(points), dtype=np.dtype({'names': ['x', 'y', 'z', 'intensity', 't', 'ring'],
                                                'formats': ['<f4', '<f4', '<f4', '<f4', '<u4', '<u2'],
                                                'offsets': [0, 4, 8, 16, 20, 24], 'itemsize': 32}))
    for i, (x, y, z, tn, ring) in enumerate(points):
        rec[i] = (x, y, z, 100.0, tn, ring)
    data = np.frombuffer(rec.tobytes(), dtype=np.uint8)
    kw = dict(header=header(store, sec, nsec, frame), height=1, width=len(points), fields=fields,
              is_bigendian=False, point_step=32, row_step=32 * len(points), data=data, is_dense=False)
    return t[CLOUD](**kw)


def write_cloud(out, kind):
    """/points in frame os_lidar, mounted by /tf_static base_link -> os_lidar (0.1, 0, 0.8,
    yaw 0.3); two clouds of three points (the middle one NaN) after /odom readings."""
    b, _ = open_bag(out, 'cloud-' + kind, kind)
    s = b.store
    b.write('/tf_static', TF, tf_msg(s, [transform(s, 300, 0, 'base_link', 'os_lidar', 0.1, 0.0, 0.8,
                                                   quat_yaw(s, 0.3))]), 300_000_000_000)
    nan = float('nan')
    for k in range(2):
        sec = 300 + k
        b.write('/odom', ODOM, odometry(s, sec, 0, 0.5 * k, 0.0, 0.0), sec * 1_000_000_000 + 1000)
        pts = [(1.0 + k, 2.0, 3.0, 0, 0), (nan, nan, nan, 50_000_000, 1), (-4.0, 0.5, 2.5, 99_000_000, 15)]
        b.write('/points', CLOUD, point_cloud(s, sec, 0, 'os_lidar', pts), sec * 1_000_000_000 + 2000)
    b.close()


# ---- the long bags: memory must not grow with a bag's length -------------------------

INTEL_SCANS = 13631


def write_long(out, name, kind, n):
    """n laser lines of a robot driving along x: /tf odom -> base_link, /odom, /scan (180
    beams in frame laser, mounted by one /tf_static), 10 Hz. The ranges repeat a short
    pattern, so the compressed bags stay small while the messages are full size."""
    b, path = open_bag(out, name, kind)
    s = b.store
    b.write('/tf_static', TF, tf_msg(s, [transform(s, 1000, 0, 'base_link', 'laser', 0.1, 0.0, 0.2,
                                                   quat_yaw(s, 0.0))]), 1000 * 1_000_000_000)
    ranges = [2.0 + (i % 7) * 0.25 for i in range(180)]
    for k in range(n):
        sec, nsec = 1000 + k // 10, (k % 10) * 100_000_000
        t_ns = sec * 1_000_000_000 + nsec
        x = 0.01 * k
        b.write('/tf', TF, tf_msg(s, [transform(s, sec, nsec, 'odom', 'base_link', x, 0.0, 0.0,
                                                quat_yaw(s, 0.0))]), t_ns)
        b.write('/odom', ODOM, odometry(s, sec, nsec, x, 0.0, 0.0), t_ns)
        b.write('/scan', SCAN, laser_scan(s, sec, nsec, 'laser', -0.5 * math.pi, math.pi / 180, 180,
                                          0.0, 50.0, ranges), t_ns)
    b.close()
    return path


def main():
    out, radish = Path(sys.argv[1]), Path(sys.argv[2])
    if out.exists():
        shutil.rmtree(out)
    (out / 'unit').mkdir(parents=True)
    (out / 'radish').mkdir(parents=True)
    (out / 'long').mkdir(parents=True)
    for kind in KINDS:
        write_known(out / 'unit', kind)
    for kind in ['db3', 'mcap', 'ros1']:
        write_bad(out / 'unit', kind)
    for kind in ['ros1', 'mcap']:
        write_cloud(out / 'unit', kind)
        for variant in ['ontime', 'late', 'shuffled']:
            write_tilt(out / 'unit', kind, variant)
    for name in ['intel', 'fr079']:
        lasers = read_carmen(radish / (name + '.clf.bz2'))
        for kind in ['db3', 'mcap-zstd', 'ros1-lz4']:
            p = write_radish(lasers, out / 'radish', name + '-' + kind, kind)
            print(f'{p}: {len(lasers)} laser lines')
    for kind in ['ros1-lz4', 'mcap-zstd', 'db3']:
        for times in [1, 10]:
            n = times * INTEL_SCANS
            p = write_long(out / 'long', f'long{times}x-{kind}', kind, n)
            print(f'{p}: {n} laser lines')
    (out / 'done').write_text('ok\n')


if __name__ == '__main__':
    main()
