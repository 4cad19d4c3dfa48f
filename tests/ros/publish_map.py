#!/usr/bin/env python3
"""map_server's part for the tests: a map_server map (YAML + PGM, trinary, as pm-map-build
--ros-yaml writes it) as a nav_msgs/OccupancyGrid, published latched on `map` until SIGINT,
or sent once with a pose through the `set_map` service:

    publish_map.py MAP.yaml [--shift DX,DY]              latched on `map`
    publish_map.py MAP.yaml --set-map X,Y,YAW [--shift DX,DY]

--shift moves the map's origin (a second map of the same site in another frame). The cells
are read as map_server reads a trinary image: 0 -> 100 (occupied), 254 -> 0 (free), anything
else -> -1 (unknown); the image's top row is the grid's last."""

import argparse
import math
import os
import sys

import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid
from nav_msgs.srv import SetMap


def read_yaml(path):
    out = {}
    for line in open(path):
        key, _, value = line.partition(':')
        out[key.strip()] = value.strip()
    return out


def read_pgm(path):
    data = open(path, 'rb').read()
    fields, pos = [], 0
    while len(fields) < 4:  # P5 width height maxval, white space separated
        while data[pos:pos + 1].isspace():
            pos += 1
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    if fields[0] != b'P5':
        raise SystemExit(f'{path}: not a binary PGM')
    w, h = int(fields[1]), int(fields[2])
    return w, h, data[pos + 1:pos + 1 + w * h]


def grid(yaml_path, shift):
    y = read_yaml(yaml_path)
    w, h, pixels = read_pgm(os.path.join(os.path.dirname(yaml_path), y['image']))
    g = OccupancyGrid()
    g.header.frame_id = 'map'
    g.info.resolution = float(y['resolution'])
    g.info.width, g.info.height = w, h
    ox, oy, _ = (float(v) for v in y['origin'].strip('[]').split(','))
    g.info.origin.position.x, g.info.origin.position.y = ox + shift[0], oy + shift[1]
    g.info.origin.orientation.w = 1.0
    cell = {0: 100, 254: 0}
    g.data = [cell.get(pixels[(h - 1 - row) * w + col], -1)
              for row in range(h) for col in range(w)]
    return g


def pose(x, y, yaw):
    p = PoseWithCovarianceStamped()
    p.header.frame_id = 'map'
    p.pose.pose.position.x, p.pose.pose.position.y = x, y
    p.pose.pose.orientation.z, p.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    p.pose.covariance[0] = p.pose.covariance[7] = 0.01
    p.pose.covariance[35] = 0.003
    return p


def main():
    a = argparse.ArgumentParser()
    a.add_argument('yaml')
    a.add_argument('--shift', default='0,0')
    a.add_argument('--set-map')
    args = a.parse_args(rospy.myargv()[1:])
    shift = [float(v) for v in args.shift.split(',')]
    rospy.init_node('pm_test_map_server', anonymous=True)
    g = grid(args.yaml, shift)
    if args.set_map:
        rospy.wait_for_service('set_map', timeout=20)
        ok = rospy.ServiceProxy('set_map', SetMap)(g, pose(*map(float, args.set_map.split(','))))
        print('set_map', 'accepted' if ok.success else 'refused', flush=True)
        return 0 if ok.success else 1
    pub = rospy.Publisher('map', OccupancyGrid, queue_size=1, latch=True)
    pub.publish(g)
    print('ready', flush=True)
    rospy.spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
