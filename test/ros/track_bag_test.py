#!/usr/bin/python3
"""rostest: the offline tool track_bag on drawn bags, the committed demo bag, and bad input."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rosbag
import rospkg
import rostest
import rospy
from std_msgs.msg import String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bag_test_utils  # noqa: E402

PKG = 'torso_tracker'


def find_track_bag():
    from catkin.find_in_workspaces import find_in_workspaces
    found = find_in_workspaces(['libexec'], project=PKG, path='track_bag', first_match_only=True)
    if not found:
        raise RuntimeError('track_bag executable not found (is devel/setup.bash sourced?)')
    return found[0]


class TrackBag(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.exe = find_track_bag()
        cls.pkg_dir = rospkg.RosPack().get_path(PKG)
        cls.tmp = tempfile.mkdtemp(prefix='torso_tracker_track_bag_')
        cls.walk = os.path.join(cls.tmp, 'walk.bag')
        cls.walk_headers = bag_test_utils.write_walk_bag(cls.walk, frames=30, empty_every=7)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_tool(self, *args):
        return subprocess.run([self.exe] + list(args), stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, universal_newlines=True, timeout=180)

    def read(self, path):
        with rosbag.Bag(path) as bag:
            return [(topic, msg, t) for topic, msg, t in bag.read_messages()]

    def test_one_torso_per_frame_with_input_headers_and_times_and_nothing_else(self):
        out = os.path.join(self.tmp, 'out.bag')
        r = self.run_tool('--input', self.walk, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        records = self.read(out)
        self.assertEqual({t for t, _, _ in records}, {'/torso'}, 'only /torso is written without --debug')
        self.assertEqual(len(records), len(self.walk_headers))
        with rosbag.Bag(self.walk) as bag:
            in_times = [t for _, _, t in bag.read_messages(topics=['/silhouette'])]
        for (topic, msg, t), want, t_in in zip(records, self.walk_headers, in_times):
            self.assertEqual((msg.header.seq, msg.header.stamp, msg.header.frame_id),
                             (want.seq, want.stamp, want.frame_id))
            self.assertEqual(t, t_in)
        for i, (_, msg, _) in enumerate(records):
            if i % 7 == 6:
                self.assertEqual((msg.box.width, msg.box.height, msg.confidence, msg.torso_segment), (0, 0, 0.0, -1))
            else:
                self.assertTrue(msg.segments, 'frame %d has a figure but no segments' % i)
        self.assertIn('frames in:       30', r.stdout)
        self.assertIn('frames out:      30', r.stdout)
        self.assertIn('mean confidence:', r.stdout)
        self.assertIn('fps:', r.stdout)

    def test_debug_adds_one_bgr8_debug_image_per_frame(self):
        out = os.path.join(self.tmp, 'debug.bag')
        r = self.run_tool('--input', self.walk, '--output', out, '--debug')
        self.assertEqual(r.returncode, 0, r.stderr)
        debug = [(m, t) for topic, m, t in self.read(out) if topic == '/debug_image']
        self.assertEqual(len(debug), len(self.walk_headers))
        for (m, _), want in zip(debug, self.walk_headers):
            self.assertEqual(m.encoding, 'bgr8')
            self.assertEqual(m.header.stamp, want.stamp)
            self.assertEqual(len(m.data), m.step * m.height)

    def test_params_file_is_applied(self):
        # Threshold 254 with a figure drawn at 255 keeps it; a figure drawn at 200 disappears.
        dim = os.path.join(self.tmp, 'dim.bag')
        with rosbag.Bag(dim, 'w') as bag:
            for i in range(3):
                stamp = rospy.Time(100 + i)
                bag.write('/silhouette', bag_test_utils.image_msg(bag_test_utils.figure() // 255 * 200, stamp, i),
                          stamp)
        params = os.path.join(self.tmp, 'high_threshold.yaml')
        with open(params, 'w') as f:
            f.write('threshold: 254\n')
        out = os.path.join(self.tmp, 'dim_out.bag')
        r = self.run_tool('--input', dim, '--output', out, '--params', params)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(all(not m.segments for _, m, _ in self.read(out)), 'threshold 254 was not applied')
        r = self.run_tool('--input', dim, '--output', out,
                          '--params', os.path.join(self.pkg_dir, 'config', 'default.yaml'))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(all(m.segments for _, m, _ in self.read(out)), 'default threshold 80 lost the figure')

    def test_committed_demo_bag_gives_one_torso_per_frame(self):
        demo = os.path.join(self.pkg_dir, 'rosbag', 'demo.bag')
        if not os.path.exists(demo):
            self.skipTest('rosbag/demo.bag is not committed yet')
        out = os.path.join(self.tmp, 'demo_out.bag')
        r = self.run_tool('--input', demo, '--output', out, '--topic', '/silhouette')
        self.assertEqual(r.returncode, 0, r.stderr)
        with rosbag.Bag(demo) as bag:
            n_in = bag.get_message_count(topic_filters=['/silhouette'])
        records = self.read(out)
        self.assertEqual(len(records), n_in)
        self.assertGreater(sum(1 for _, m, _ in records if m.box.width > 0), 0, 'no torso in the whole demo bag')

    def test_missing_file_is_a_clear_error(self):
        r = self.run_tool('--input', os.path.join(self.tmp, 'nope.bag'), '--output', os.path.join(self.tmp, 'x.bag'))
        self.assertEqual(r.returncode, 1)
        self.assertIn('cannot read input bag', r.stderr)

    def test_missing_topic_is_a_clear_error_listing_the_topics(self):
        out = os.path.join(self.tmp, 'never.bag')
        r = self.run_tool('--input', self.walk, '--output', out, '--topic', '/camera/image')
        self.assertEqual(r.returncode, 1)
        self.assertIn("topic '/camera/image' is not in", r.stderr)
        self.assertIn('/silhouette', r.stderr)
        self.assertFalse(os.path.exists(out), 'an output was created for a failed run')

    def test_wrong_message_type_is_a_clear_error(self):
        r = self.run_tool('--input', self.walk, '--output', os.path.join(self.tmp, 'y.bag'), '--topic', '/notes')
        self.assertEqual(r.returncode, 1)
        self.assertIn('std_msgs/String, expected sensor_msgs/Image', r.stderr)

    def test_not_a_bag_is_a_clear_error(self):
        junk = os.path.join(self.tmp, 'junk.bag')
        with open(junk, 'w') as f:
            f.write('not a bag\n')
        r = self.run_tool('--input', junk, '--output', os.path.join(self.tmp, 'z.bag'))
        self.assertEqual(r.returncode, 1)
        self.assertIn('cannot open input bag', r.stderr)

    def test_bad_arguments_exit_2_with_usage(self):
        for args in ([], ['--input', self.walk], ['--output', 'x.bag'], ['--input'], ['--frobnicate'],
                     ['--input', self.walk, '--output']):
            r = self.run_tool(*args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn('usage:', r.stderr, args)
        r = self.run_tool('--help')
        self.assertEqual(r.returncode, 0)
        self.assertIn('--input IN.bag', r.stdout)

    def test_bad_params_file_is_a_clear_error(self):
        params = os.path.join(self.tmp, 'bad.yaml')
        with open(params, 'w') as f:
            f.write('threshold: 999\n')
        r = self.run_tool('--input', self.walk, '--output', os.path.join(self.tmp, 'w.bag'), '--params', params)
        self.assertEqual(r.returncode, 1)
        self.assertIn('threshold', r.stderr)
        self.assertIn('outside', r.stderr)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'track_bag', TrackBag, sys.argv)
