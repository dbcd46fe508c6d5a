#!/usr/bin/python3
"""Stand-in for track_bag in tests, with errors known in advance so the expected scores can be worked
out by hand. Same options as track_bag.

/torso: the ground truth shifted right by SHIFT pixels. /torsos (bags of several people): every true
person's box shifted by SHIFT with track id 10 + person id, except that person 2 is left out in the
frames DROP_P2, tracks 11 and 12 trade persons from frame SWAP_AT on, every FP_EVERY-th frame has a
confident box in the corner where no torso is (a false positive) and the others one of low confidence
(none); primary is the entry of track 11.

With --halves, /torso's segments are the two halves of the image instead of the true ones: segment 0
the left half (x < width / 2) labelled torso, segment 1 the right half labelled leg, torso_segment 0;
with --params (any file: the thesis variant in the tests) both unlabelled and torso_segment 1."""
import argparse
import copy
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', 'scripts'))
from torso_eval import rosio  # noqa: E402

import rosbag  # noqa: E402
from geometry_msgs.msg import Point32, Polygon  # noqa: E402
from sensor_msgs.msg import RegionOfInterest  # noqa: E402
from torso_tracker.msg import Segment, TrackedTorso  # noqa: E402

SHIFT = 4
DROP_P2 = (2, 3)
SWAP_AT = 6
FP_EVERY = 10
CORNER = RegionOfInterest(x_offset=0, y_offset=0, width=6, height=6)


def tracks(truth, frame):
    out = copy.deepcopy(truth)
    out.torsos = []
    for person in truth.torsos:
        if person.track_id == 2 and frame in DROP_P2:
            continue
        t = copy.deepcopy(person)
        if t.box.width > 0:
            t.box.x_offset += SHIFT
        t.track_id = 10 + t.track_id
        if frame >= SWAP_AT and t.track_id in (11, 12):
            t.track_id = 23 - t.track_id
        out.torsos.append(t)
    corner = TrackedTorso(track_id=99, state='held', box=CORNER, confidence=0.9 if frame % FP_EVERY == 0 else 0.1)
    out.torsos.append(corner)
    out.primary = next((k for k, t in enumerate(out.torsos) if t.track_id == 11), -1)
    return out


def halves(width, height, labelled):
    """The two halves of the image as segments (see the module text) and the torso segment."""
    def rect(x0, x1):
        return Polygon(points=[Point32(x=float(x), y=float(y), z=0.0)
                               for x, y in ((x0, 0), (x1, 0), (x1, height - 1), (x0, height - 1))])
    left, right = rect(0, width // 2 - 1), rect(width // 2, width - 1)
    labels = ('torso', 'leg') if labelled else ('', '')
    return [Segment(polygon=left, label=labels[0]), Segment(polygon=right, label=labels[1])], 0 if labelled else 1


def main():
    p = argparse.ArgumentParser()
    p.add_argument('--input', required=True)
    p.add_argument('--output', required=True)
    p.add_argument('--topic', required=True)
    p.add_argument('--params')
    p.add_argument('--debug', action='store_true')
    p.add_argument('--quiet', action='store_true')
    p.add_argument('--halves', action='store_true')
    a = p.parse_args()
    with rosbag.Bag(a.input) as src:
        first = next(m for _, m, _ in src.read_messages(topics=[a.topic]))
    size = (first.width, first.height)
    with rosbag.Bag(a.input) as src, rosbag.Bag(a.output, 'w') as dst:
        for topic, msg, t in src.read_messages(topics=[rosio.TRUTH_TOPIC, rosio.TRUTHS_TOPIC, a.topic]):
            if topic == a.topic:
                if a.debug:
                    dst.write(rosio.DEBUG_TOPIC, msg, t)
            elif topic == rosio.TRUTHS_TOPIC:
                dst.write(rosio.TRACKS_TOPIC, tracks(msg, msg.header.seq), t)
            else:
                out = copy.deepcopy(msg)
                if out.box.width > 0:
                    out.box.x_offset += SHIFT
                if a.halves:
                    out.segments, out.torso_segment = halves(*size, labelled=not a.params)
                dst.write(rosio.TRACK_TOPIC, out, t)


if __name__ == '__main__':
    main()
