#!/usr/bin/python3
"""Write a long bag by looping the /silhouette frames of a short one with ever-increasing stamps (so the
tracker never sees time go backwards), LZ4-compressed so 100,000 silhouettes stay small on disk.

  loop_bag.py --input IN.bag --output OUT.bag --frames 100000 [--topic /silhouette] [--rate 30]
"""
import argparse
import sys

import rosbag
import rospy


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--input', required=True)
    ap.add_argument('--output', required=True)
    ap.add_argument('--frames', type=int, required=True)
    ap.add_argument('--topic', default='/silhouette')
    ap.add_argument('--rate', type=float, default=30.0)
    a = ap.parse_args()
    with rosbag.Bag(a.input) as bag:
        msgs = [m for _, m, _ in bag.read_messages(topics=[a.topic])]
    if not msgs:
        sys.exit('loop_bag: no messages on %s in %s' % (a.topic, a.input))
    t0 = rospy.Time(1000)
    with rosbag.Bag(a.output, 'w', compression=rosbag.Compression.LZ4) as out:
        for i in range(a.frames):
            m = msgs[i % len(msgs)]
            t = t0 + rospy.Duration.from_sec(i / a.rate)
            m.header.stamp = t
            m.header.seq = i
            out.write(a.topic, m, t)
    print('loop_bag: %d frames (%d distinct) -> %s' % (a.frames, len(msgs), a.output))


if __name__ == '__main__':
    main()
