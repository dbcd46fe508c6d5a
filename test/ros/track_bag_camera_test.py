#!/usr/bin/python3
"""rostest: track_bag --camera (the camera front end before the tracker) on generated camera videos, PNG
folders and bags."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import cv2
import numpy as np
import rosbag
import rospkg
import rospy
import rostest
from sensor_msgs.msg import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from track_bag_test import find_track_bag  # noqa: E402

PKG = 'torso_tracker'


def iou(a, b):
    ax, ay, aw, ah = a
    bx, by, bw, bh = b
    w = min(ax + aw, bx + bw) - max(ax, bx)
    h = min(ay + ah, by + bh) - max(ay, by)
    inter = max(0, w) * max(0, h)
    union = aw * ah + bw * bh - inter
    return inter / float(union) if union > 0 else 0.0


def box(roi):
    return (roi.x_offset, roi.y_offset, roi.width, roi.height)


class TrackBagCamera(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.exe = find_track_bag()
        cls.pkg_dir = rospkg.RosPack().get_path(PKG)
        cls.tmp = tempfile.mkdtemp(prefix='torso_tracker_camera_')
        cls.bag = os.path.join(cls.tmp, 'walk.bag')
        cls.png = os.path.join(cls.tmp, 'png')
        cls.generate(cls.bag, cls.png, lead_in=10)
        cls.truth = cls.read_truth(cls.bag)
        cls.video = os.path.join(cls.tmp, 'walk.avi')
        writer = cv2.VideoWriter(cls.video, cv2.VideoWriter_fourcc(*'MJPG'), 30, (320, 240))
        for name in sorted(os.listdir(cls.png)):
            writer.write(cv2.imread(os.path.join(cls.png, name)))
        writer.release()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def generate(cls, bag, png, lead_in):
        script = os.path.join(cls.pkg_dir, 'scripts', 'generate_camera_bag.py')
        subprocess.run(['/usr/bin/python3', script, '--motion', 'walk_across', '--seed', '1', '--frames', '40',
                        '--lead-in', str(lead_in), '--out', bag] + (['--png-dir', png] if png else []),
                       check=True, stdout=subprocess.DEVNULL, timeout=240)

    @staticmethod
    def read_truth(bag_path):
        with rosbag.Bag(bag_path) as bag:
            return [box(m.box) for _, m, _ in bag.read_messages(topics=['/torso_ground_truth'])]

    def run_tool(self, *args):
        return subprocess.run([self.exe] + list(args), stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, universal_newlines=True, timeout=180)

    def torsos(self, path):
        with rosbag.Bag(path) as bag:
            return [m for _, m, _ in bag.read_messages(topics=['/torso'])]

    def mean_iou(self, torsos, truth, skip=5):
        frames = [i for i, t in enumerate(truth) if t[2] > 0][skip:]
        self.assertEqual(len(torsos), len(truth), 'one /torso per frame')
        return np.mean([iou(box(torsos[i].box), truth[i]) for i in frames])

    def test_camera_video_folder_and_bag_of_a_walking_figure_give_its_torso(self):
        for source in (self.video, self.png, self.bag):
            out = os.path.join(self.tmp, 'out.bag')
            r = self.run_tool('--camera', '--input', source, '--output', out)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn('camera front end', r.stdout)
            self.assertGreaterEqual(self.mean_iou(self.torsos(out), self.truth), 0.5, source)

    def test_without_camera_the_same_video_is_thresholded_grey_and_gives_no_torso_of_the_figure(self):
        out = os.path.join(self.tmp, 'grey.bag')
        r = self.run_tool('--input', self.video, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertLess(self.mean_iou(self.torsos(out), self.truth), 0.3, 'the front end made no difference')

    def test_debug_writes_one_mono8_silhouette_per_frame_with_the_input_header(self):
        out = os.path.join(self.tmp, 'debug.bag')
        r = self.run_tool('--camera', '--input', self.bag, '--output', out, '--debug')
        self.assertEqual(r.returncode, 0, r.stderr)
        with rosbag.Bag(out) as bag:
            sil = [m for _, m, _ in bag.read_messages(topics=['/silhouette'])]
            dbg = bag.get_message_count(topic_filters=['/debug_image'])
        with rosbag.Bag(self.bag) as bag:
            stamps = [m.header.stamp for _, m, _ in bag.read_messages(topics=['/camera/image_raw'])]
        self.assertEqual([m.header.stamp for m in sil], stamps)
        self.assertTrue(all(m.encoding == 'mono8' and set(np.frombuffer(m.data, np.uint8)) <= {0, 255} for m in sil))
        self.assertEqual(dbg, len(stamps))

    def test_figure_in_view_from_the_first_frame_is_found_in_the_first_frames(self):
        bag = os.path.join(self.tmp, 'no_lead_in.bag')
        self.generate(bag, None, lead_in=0)
        truth = self.read_truth(bag)
        out = os.path.join(self.tmp, 'no_lead_in_out.bag')
        r = self.run_tool('--camera', '--input', bag, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        torsos = self.torsos(out)
        early = [iou(box(torsos[i].box), truth[i]) for i in range(3, 13)]
        self.assertGreaterEqual(np.mean(early), 0.5, 'frames 3-12: %s' % np.round(early, 2))

    def test_a_frame_of_an_unsupported_encoding_is_dropped_with_an_error_and_the_rest_tracked(self):
        path = os.path.join(self.tmp, 'mixed.bag')
        with rosbag.Bag(self.bag) as src, rosbag.Bag(path, 'w') as dst:
            for i, (topic, m, t) in enumerate(src.read_messages(topics=['/camera/image_raw'])):
                if i == 20:
                    m = Image(header=m.header, height=m.height, width=m.width, encoding='mono16', step=2 * m.width,
                              data=bytes(2 * m.width * m.height))
                dst.write(topic, m, t)
        out = os.path.join(self.tmp, 'mixed_out.bag')
        r = self.run_tool('--camera', '--input', path, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn('dropped: unsupported camera encoding', r.stderr)
        self.assertEqual(len(self.torsos(out)), len(self.truth) - 1)
        self.assertIn('frames dropped:  1', r.stdout)

    def test_silhouette_params_are_applied_and_bad_ones_refused(self):
        params = os.path.join(self.tmp, 'frozen.yaml')
        with open(params, 'w') as f:
            f.write('open_size: 51\n')  # an opening of 51 px leaves nothing of a figure 40 px wide
        out = os.path.join(self.tmp, 'frozen_out.bag')
        r = self.run_tool('--camera', '--input', self.bag, '--output', out, '--silhouette-params', params)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(all(m.box.width == 0 for m in self.torsos(out)), 'open_size 51 was not applied')
        with open(params, 'w') as f:
            f.write('no_such_key: 1\n')
        r = self.run_tool('--camera', '--input', self.bag, '--output', out, '--silhouette-params', params)
        self.assertEqual(r.returncode, 2)
        self.assertIn('unknown parameter', r.stderr)
        r = self.run_tool('--input', self.bag, '--output', out, '--silhouette-params', params)
        self.assertEqual(r.returncode, 2, 'silhouette parameters without --camera')


if __name__ == '__main__':
    rostest.rosrun(PKG, 'track_bag_camera', TrackBagCamera)
