#!/usr/bin/python3
"""Test bags written by ROS's own writer (Debian's python3-rosbag), never by Cairn.

write_ros1_bags.py OUT_DIR [--repeat R] [--points N] writes, with a fixed seed:
  scans.bag + scans.txt + scans.json  a robot driving through a box room (about 20 x 10 x 3 m): /tf (map -> base_link, 20 Hz),
                         /tf_static (base_link -> lidar), /points PointCloud2 at 5 Hz stamped at
                         /tf samples. scans.txt holds the same scans for an OctoMap ScanGraph:
                         per scan "scan x y z qx qy qz qw n" (lidar in map), then n lines "x y z"
                         (lidar frame, the float32 values the bag holds); scans.log the same as
                         octomap-tools' log2graph reads it (NODE x y z roll pitch yaw, points).
                         --repeat R drives the same 8 m R times, back and forth (R x the scans
                         over the same place: scripts/bench-bags' streaming check); --points N
                         points per scan (1500). scans.json holds every message of scans.bag as
                         values (stamps as sec/nsec, points as the float32 values), from which
                         write_ros2_mcap.mjs writes the same bag with Foxglove's MCAP writer.
  layouts.bag + layouts.json   one topic per PointCloud2 layout variant; the json lists each
                         topic's expected finite points and NaN count.
  interp.bag             /tf map->base_link at t=1 (x=0, yaw 0) and t=2 (x=1, yaw 90 deg),
                         /tf_static base_link->lidar (z=1); /points at t=1.5 (one point (1,0,0))
                         and at t=2.5 (past the newest transform).
  scan.bag               /scan LaserScan, ranges [1, inf, nan, 0.01, 5], range 0.05..4 m.
  ranges.bag + ranges.json  /sonar sensor_msgs/Range (field_of_view 0.4, 0.05..4 m) in frame sonar
                         (/tf_static base_link->sonar: (0.2, 0, 0.3)); /tf map->base_link at t=1
                         (x=0, yaw 0) and t=2 (x=2, yaw 90 deg). Readings: t=1.25 +inf, t=1.5 2.0,
                         t=1.75 -inf, t=1.8 NaN, t=1.9 5.0 (past max_range), t=2.5 1.0 (past
                         the newest transform). ranges.json: the same messages as values (inf
                         and NaN as strings), for write_ros2_mcap.mjs.
  chatter.bag            only /chatter (std_msgs/String).
"""
import json
import math
import os
import random
import struct
import sys

import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import LaserScan, PointCloud2, PointField, Range
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

out = sys.argv[1]
repeat = int(sys.argv[sys.argv.index('--repeat') + 1]) if '--repeat' in sys.argv else 1
points_per_scan = int(sys.argv[sys.argv.index('--points') + 1]) if '--points' in sys.argv else 1500
rng = random.Random(35)


def T(t):
    return rospy.Time.from_sec(t)


def tf(t, parent, child, xyz, yaw):
    m = TransformStamped()
    m.header.stamp = T(t)
    m.header.frame_id = parent
    m.child_frame_id = child
    m.transform.translation.x, m.transform.translation.y, m.transform.translation.z = xyz
    m.transform.rotation.z = math.sin(yaw / 2)
    m.transform.rotation.w = math.cos(yaw / 2)
    return m


def f32(v):
    return struct.unpack('<f', struct.pack('<f', v))[0]


def cloud(t, frame, points, fmt='<fff', fields=None, point_step=12, offsets=(0, 4, 8), row_pad=0,
          height=1, bigendian=False, extra=b''):
    """A PointCloud2 of `points`; x, y, z packed with struct format `fmt` at `offsets`."""
    pc = PointCloud2()
    pc.header.stamp = T(t)
    pc.header.frame_id = frame
    pc.height = height
    pc.width = len(points) // height
    dtype = 8 if 'd' in fmt else 7
    pc.fields = fields or [PointField(n, o, dtype, 1) for n, o in zip('xyz', offsets)]
    pc.is_bigendian = bigendian
    pc.point_step = point_step
    pc.row_step = pc.width * point_step + row_pad
    rows = []
    for r in range(height):
        row = bytearray()
        for p in points[r * pc.width:(r + 1) * pc.width]:
            b = bytearray(point_step)
            size = 8 if dtype == 8 else 4
            for v, o in zip(p, offsets):
                b[o:o + size] = struct.pack(fmt[0] + fmt[1], v)
            row += b
        rows.append(bytes(row) + b'\x7f' * row_pad)
    pc.data = b''.join(rows) + extra
    pc.is_dense = False
    return pc


def room_hits(origin, n):
    """n points where random rays from `origin` meet the walls of a box room. The walls lie inside
    voxels of 0.1 m, not on their faces, where float rounding alone would pick the voxel."""
    lo, hi = (-5.03, -4.97, -0.04), (15.04, 5.03, 3.03)
    hits = []
    while len(hits) < n:
        d = [rng.gauss(0, 1) for _ in range(3)]
        norm = math.sqrt(sum(c * c for c in d))
        d = [c / norm for c in d]
        s = min(((hi[i] if d[i] > 0 else lo[i]) - origin[i]) / d[i] for i in range(3) if abs(d[i]) > 1e-9)
        if s < 30:
            hits.append([origin[i] + s * d[i] for i in range(3)])
    return hits


def rotz(yaw, v):
    c, s = math.cos(yaw), math.sin(yaw)
    return [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]


# scans.bag: lidar 0.5 m above base_link, turned 0.3 rad; base_link drives and turns.
lidar_z, lidar_yaw = 0.5, 0.3
scenario = []  # every message of scans.bag, in order: (topic, record time, message as values)


def stamp(t):
    return {'sec': t.secs, 'nanosec': t.nsecs}


def tf_values(msg):
    return {'transforms': [{'header': {'stamp': stamp(x.header.stamp), 'frame_id': x.header.frame_id},
                            'child_frame_id': x.child_frame_id,
                            'translation': [x.transform.translation.x, x.transform.translation.y,
                                            x.transform.translation.z],
                            'rotation': [x.transform.rotation.x, x.transform.rotation.y, x.transform.rotation.z,
                                         x.transform.rotation.w]} for x in msg.transforms]}


def record(bag, topic, msg, t):
    bag.write(topic, msg, t)
    if isinstance(msg, TFMessage):
        values = tf_values(msg)
    else:
        values = {'header': {'stamp': stamp(msg.header.stamp), 'frame_id': msg.header.frame_id},
                  'height': msg.height, 'width': msg.width, 'point_step': msg.point_step, 'row_step': msg.row_step,
                  'is_bigendian': msg.is_bigendian, 'is_dense': msg.is_dense,
                  'fields': [{'name': f.name, 'offset': f.offset, 'datatype': f.datatype, 'count': f.count}
                             for f in msg.fields],
                  'data': list(msg.data)}
    scenario.append({'topic': topic, 'time': stamp(t), 'message': values})


with rosbag.Bag(os.path.join(out, 'scans.bag'), 'w') as bag, open(os.path.join(out, 'scans.txt'), 'w') as txt, \
        open(os.path.join(out, 'scans.log'), 'w') as log:
    record(bag, '/tf_static', TFMessage([tf(0.0, 'base_link', 'lidar', (0, 0, lidar_z), lidar_yaw)]), T(0.001))
    for k in range(80 * repeat + 1):  # 4 s at 20 Hz per pass
        t = 1.0 + k * 0.05
        leg, u = divmod(k, 80)
        if leg == repeat:
            leg, u = repeat - 1, 80
        s_along = u * 0.05 if leg % 2 == 0 else (80 - u) * 0.05  # back and forth over the same 8 m
        x, yaw = 2.0 * s_along, 0.25 * s_along
        record(bag, '/tf', TFMessage([tf(t, 'map', 'base_link', (x, 0.3 * math.sin(s_along), 0), yaw)]), T(t + 0.002))
        if k % 4 == 0:
            yaw_l = yaw + lidar_yaw
            o = [x, 0.3 * math.sin(s_along), lidar_z]
            world = room_hits(o, points_per_scan)
            local = [[f32(c) for c in rotz(-yaw_l, [p[0] - o[0], p[1] - o[1], p[2] - o[2]])] for p in world]
            record(bag, '/points', cloud(t, 'lidar', local), T(t + 0.004))
            txt.write('scan %r %r %r 0 0 %r %r %d\n' % (o[0], o[1], o[2], math.sin(yaw_l / 2), math.cos(yaw_l / 2),
                                                        len(local)))
            log.write('NODE %r %r %r 0 0 %r\n' % (o[0], o[1], o[2], yaw_l))
            for p in local:
                txt.write('%r %r %r\n' % tuple(p))
                log.write('%r %r %r\n' % tuple(p))

with open(os.path.join(out, 'scans.json'), 'w') as f:
    json.dump(scenario, f)

# layouts.bag: every layout carries the same points in frame 'sensor' (= map).
pts = [[1.5, -2.25, 0.75], [3.125, 0.5, -1.0], [-0.5, 4.0, 2.5], [0.25, 0.125, 8.0], [7.0, -3.0, 0.0], [2.0, 2.0, 2.0]]
nan = float('nan')
expected = {}
with rosbag.Bag(os.path.join(out, 'layouts.bag'), 'w') as bag:
    bag.write('/tf_static', TFMessage([tf(0.0, 'map', 'sensor', (0, 0, 0), 0)]), T(0.001))
    t = 1.0
    variants = {
        '/float32': cloud(t, 'sensor', pts),
        '/float64': cloud(t, 'sensor', pts, fmt='<ddd', point_step=24, offsets=(0, 8, 16)),
        # x after an intensity field, y and z out of order, 32-byte points
        '/padded': cloud(t, 'sensor', pts, point_step=32, offsets=(4, 20, 12),
                         fields=[PointField('intensity', 0, 7, 1), PointField('x', 4, 7, 1),
                                 PointField('z', 12, 7, 1), PointField('y', 20, 7, 1)]),
        '/organized': cloud(t, 'sensor', pts, height=3, row_pad=5),
        '/bigendian': cloud(t, 'sensor', pts, fmt='>fff', bigendian=True),
        '/nan': cloud(t, 'sensor', pts[:3] + [[nan, 1, 1], [1, float('inf'), 1]] + pts[3:]),
    }
    for topic, msg in variants.items():
        bag.write(topic, msg, T(t + 0.01))
        exact = topic == '/float64'
        expected[topic] = {'points': [[c if exact else f32(c) for c in p] for p in pts],
                           'nonfinite': 2 if topic == '/nan' else 0}
with open(os.path.join(out, 'layouts.json'), 'w') as f:
    json.dump(expected, f)

with rosbag.Bag(os.path.join(out, 'interp.bag'), 'w') as bag:
    bag.write('/tf_static', TFMessage([tf(0.0, 'base_link', 'lidar', (0, 0, 1.0), 0)]), T(0.001))
    bag.write('/tf', TFMessage([tf(1.0, 'map', 'base_link', (0, 0, 0), 0)]), T(1.0))
    bag.write('/points', cloud(1.5, 'lidar', [[1, 0, 0]]), T(1.5))
    bag.write('/tf', TFMessage([tf(2.0, 'map', 'base_link', (1, 0, 0), math.pi / 2)]), T(2.0))
    bag.write('/points', cloud(2.5, 'lidar', [[1, 0, 0]]), T(2.5))

with rosbag.Bag(os.path.join(out, 'scan.bag'), 'w') as bag:
    bag.write('/tf_static', TFMessage([tf(0.0, 'map', 'laser', (0, 0, 0.2), 0)]), T(0.001))
    s = LaserScan()
    s.header.stamp = T(1.0)
    s.header.frame_id = 'laser'
    s.angle_min, s.angle_increment = 0.0, math.pi / 8
    s.range_min, s.range_max = 0.05, 4.0
    s.ranges = [1.0, float('inf'), nan, 0.01, 5.0]
    bag.write('/scan', s, T(1.0))

def special(v):
    return 'nan' if math.isnan(v) else ('inf' if v > 0 else '-inf') if math.isinf(v) else v


ranges = []  # every message of ranges.bag as values
with rosbag.Bag(os.path.join(out, 'ranges.bag'), 'w') as bag:
    def put(topic, msg, t):
        bag.write(topic, msg, T(t))
        if isinstance(msg, TFMessage):
            values = tf_values(msg)
        else:
            values = {'header': {'stamp': stamp(msg.header.stamp), 'frame_id': msg.header.frame_id},
                      'radiation_type': msg.radiation_type, 'field_of_view': msg.field_of_view,
                      'min_range': msg.min_range, 'max_range': msg.max_range, 'range': special(msg.range)}
        ranges.append({'topic': topic, 'time': stamp(T(t)), 'message': values})

    put('/tf_static', TFMessage([tf(0.0, 'base_link', 'sonar', (0.2, 0, 0.3), 0)]), 0.001)
    put('/tf', TFMessage([tf(1.0, 'map', 'base_link', (0, 0, 0), 0)]), 1.0)
    for t, reading in [(1.25, float('inf')), (1.5, 2.0), (1.75, float('-inf')), (1.8, nan), (1.9, 5.0)]:
        r = Range()
        r.header.stamp = T(t)
        r.header.frame_id = 'sonar'
        r.radiation_type = Range.ULTRASOUND
        r.field_of_view, r.min_range, r.max_range, r.range = 0.4, 0.05, 4.0, reading
        put('/sonar', r, t)
    put('/tf', TFMessage([tf(2.0, 'map', 'base_link', (2, 0, 0), math.pi / 2)]), 2.0)
    r.header.stamp = T(2.5)
    r.range = 1.0
    put('/sonar', r, 2.5)
with open(os.path.join(out, 'ranges.json'), 'w') as f:
    json.dump(ranges, f)

with rosbag.Bag(os.path.join(out, 'chatter.bag'), 'w') as bag:
    bag.write('/chatter', String('hello'), T(1.0))
