#!/usr/bin/python3
"""rostest: rosbag play into the nodelet gives exactly one /torso per input frame, headers unchanged."""
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rosbag
import rospy
import rostest
from torso_tracker.msg import TorsoStamped

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bag_test_utils  # noqa: E402

PKG = 'torso_tracker'


class BagPlayback(unittest.TestCase):
    def setUp(self):
        self.received = []
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber('/torso', TorsoStamped, self._on_torso, queue_size=1000)
        self.tmp = tempfile.mkdtemp(prefix='torso_tracker_playback_')

    def tearDown(self):
        self.sub.unregister()

    def _on_torso(self, msg):
        with self.lock:
            self.received.append(msg)

    def _wait_for_nodelet_subscription(self, topic='/silhouette', timeout=20.0):
        # The nodelet is lazy: it subscribes its input once /torso has our subscriber.
        master = rospy.get_master()
        deadline = time.time() + timeout
        while time.time() < deadline:
            _, _, state = master.getSystemState()
            subs = [s for t, s in state[1] if t == topic]
            if subs and subs[0]:
                return True
            time.sleep(0.1)
        return False

    def _play(self, bag_path, expected, rate):
        self.assertTrue(self._wait_for_nodelet_subscription(), 'the nodelet never subscribed /silhouette')
        with self.lock:
            self.received = []
        # --wait-for-subscribers: no frame is published before the nodelet's connection exists.
        subprocess.run(['rosbag', 'play', '-q', '--wait-for-subscribers', '-r', str(rate), bag_path,
                        '--topics', '/silhouette'], check=True, stdin=subprocess.DEVNULL, timeout=120)
        deadline = time.time() + 30.0
        while time.time() < deadline:
            with self.lock:
                if len(self.received) >= len(expected):
                    break
            time.sleep(0.1)
        time.sleep(0.5)  # anything extra would arrive now
        with self.lock:
            got = list(self.received)
        self.assertEqual(len(got), len(expected), 'expected one /torso per input frame')
        # Not header.seq: the nodelet's publisher (roscpp) numbers the messages itself on the wire.
        for want, msg in zip(expected, got):
            self.assertEqual(msg.header.stamp, want.stamp)
            self.assertEqual(msg.header.frame_id, want.frame_id)
        return got

    def test_one_torso_per_frame_of_a_drawn_bag_including_empty_frames(self):
        path = os.path.join(self.tmp, 'walk.bag')
        headers = bag_test_utils.write_walk_bag(path, frames=40, empty_every=10)
        got = self._play(path, headers, rate=2.0)
        empty = [m for i, m in enumerate(got) if i % 10 == 9]
        for m in empty:
            self.assertEqual((m.box.width, m.box.height, m.confidence, m.torso_segment), (0, 0, 0.0, -1))
        figures = [m for i, m in enumerate(got) if i % 10 != 9]
        self.assertTrue(all(m.segments for m in figures), 'a frame with a figure had no segments')

    def test_one_torso_per_frame_of_the_committed_demo_bag(self):
        import rospkg
        path = os.path.join(rospkg.RosPack().get_path(PKG), 'rosbag', 'demo.bag')
        if not os.path.exists(path):
            self.skipTest('rosbag/demo.bag is not committed yet')
        with rosbag.Bag(path) as bag:
            headers = [m.header for _, m, _ in bag.read_messages(topics=['/silhouette'])]
        self.assertGreater(len(headers), 0)
        self._play(path, headers, rate=1.0)


if __name__ == '__main__':
    rospy.init_node('bag_playback_test')
    rostest.rosrun(PKG, 'bag_playback', BagPlayback, sys.argv)
