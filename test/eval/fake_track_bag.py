#!/usr/bin/python3
"""Stand-in for track_bag in tests: publishes the ground truth shifted right by SHIFT pixels on /torso,
so the expected scores can be worked out by hand. Same options as track_bag."""
import argparse
import copy
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', 'scripts'))
from torso_eval import rosio  # noqa: E402

import rosbag  # noqa: E402

SHIFT = 4

p = argparse.ArgumentParser()
p.add_argument('--input', required=True)
p.add_argument('--output', required=True)
p.add_argument('--topic', required=True)
p.add_argument('--params')
p.add_argument('--debug', action='store_true')
a = p.parse_args()
with rosbag.Bag(a.input) as src, rosbag.Bag(a.output, 'w') as dst:
    for topic, msg, t in src.read_messages(topics=[rosio.TRUTH_TOPIC, a.topic]):
        if topic == a.topic:
            if a.debug:
                dst.write(rosio.DEBUG_TOPIC, msg, t)
            continue
        out = copy.deepcopy(msg)
        if out.box.width > 0:
            out.box.x_offset += SHIFT
        dst.write(rosio.TRACK_TOPIC, out, t)
