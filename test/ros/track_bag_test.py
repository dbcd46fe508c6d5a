#!/usr/bin/python3
"""rostest: the offline tool track_bag on drawn bags, folders of PNGs, videos, the committed demo bag, and bad input."""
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

    def read(self, path, topic=None):
        with rosbag.Bag(path) as bag:
            return [(topic, msg, t) for topic, msg, t in bag.read_messages(topics=[topic] if topic else None)]

    def test_one_torso_per_frame_with_input_headers_and_times_and_nothing_else(self):
        out = os.path.join(self.tmp, 'out.bag')
        r = self.run_tool('--input', self.walk, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual({t for t, _, _ in self.read(out)}, {'/torso', '/torsos'},
                         'only /torso and /torsos are written without --debug')
        records = self.read(out, '/torso')
        arrays = self.read(out, '/torsos')
        self.assertEqual(len(records), len(self.walk_headers))
        self.assertEqual(len(arrays), len(self.walk_headers))
        def box(b):
            return (b.x_offset, b.y_offset, b.width, b.height)

        for (_, torso, t), (_, array, t_array) in zip(records, arrays):
            header = (array.header.seq, array.header.stamp, array.header.frame_id)
            self.assertEqual((header, t_array), ((torso.header.seq, torso.header.stamp, torso.header.frame_id), t))
            if array.primary >= 0:
                self.assertEqual(box(array.torsos[array.primary].box), box(torso.box), 'torso is not the primary figure')
            else:
                self.assertEqual(torso.box.width, 0)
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
        self.assertTrue(all(not m.segments for _, m, _ in self.read(out, '/torso')), 'threshold 254 was not applied')
        r = self.run_tool('--input', dim, '--output', out,
                          '--params', os.path.join(self.pkg_dir, 'config', 'default.yaml'))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(all(m.segments for _, m, _ in self.read(out, '/torso')), 'default threshold 80 lost the figure')

    def test_committed_demo_bag_gives_one_torso_per_frame(self):
        demo = os.path.join(self.pkg_dir, 'rosbag', 'demo.bag')
        if not os.path.exists(demo):
            self.skipTest('rosbag/demo.bag is not committed yet')
        out = os.path.join(self.tmp, 'demo_out.bag')
        r = self.run_tool('--input', demo, '--output', out, '--topic', '/silhouette')
        self.assertEqual(r.returncode, 0, r.stderr)
        with rosbag.Bag(demo) as bag:
            n_in = bag.get_message_count(topic_filters=['/silhouette'])
        records = self.read(out, '/torso')
        self.assertEqual(len(records), n_in)
        self.assertGreater(sum(1 for _, m, _ in records if m.box.width > 0), 0, 'no torso in the whole demo bag')

    def test_two_people_keep_two_track_ids_on_torsos(self):
        # Two figures walking towards each other, 100 px apart at the end: two tracks, ids fixed from the third frame.
        path = os.path.join(self.tmp, 'two.bag')
        with rosbag.Bag(path, 'w') as bag:
            for i in range(20):
                img = np.maximum(bag_test_utils.figure(320, 120, -130 + 4 * i), bag_test_utils.figure(320, 120, 130 - 4 * i))
                stamp = rospy.Time(1600000000) + rospy.Duration(0.1 * i)
                bag.write('/silhouette', bag_test_utils.image_msg(img, stamp, i), stamp)
        out = os.path.join(self.tmp, 'two_out.bag')
        r = self.run_tool('--input', path, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn('tracks:          2', r.stdout)
        arrays = [m for _, m, _ in self.read(out, '/torsos')]
        self.assertEqual(len(arrays), 20)
        def left_id(array):
            return min(array.torsos, key=lambda t: t.box.x_offset).track_id

        for i, array in enumerate(arrays[2:], 2):
            self.assertEqual([t.track_id for t in array.torsos], [1, 2], 'frame %d' % i)
            self.assertEqual(left_id(array), left_id(arrays[2]), 'the ids swapped at frame %d' % i)

    def test_features_csv_has_one_row_per_frame_and_figure_matching_the_bag(self):
        # issue 14: the confidence features for scripts/fit_confidence
        out, csv_path = os.path.join(self.tmp, 'feat.bag'), os.path.join(self.tmp, 'feat.csv')
        r = self.run_tool('--input', self.walk, '--output', out, '--features', csv_path)
        self.assertEqual(r.returncode, 0, r.stderr)
        import csv
        with open(csv_path) as f:
            rows = list(csv.reader(f))
        header, rows = rows[0], rows[1:]
        self.assertEqual(len(set(header)), len(header), 'no duplicate columns')
        self.assertEqual(header[:3], ['seq', 'stamp', 'track_id'])
        self.assertIn('area_confidence', header)
        self.assertTrue(rows, 'rows for the frames with a figure')
        self.assertTrue(all(len(row) == len(header) for row in rows))
        torso = {m.header.seq: m for _, m, _ in self.read(out, '/torso')}
        col = {n: k for k, n in enumerate(header)}
        for row in rows:
            if row[col['primary']] == '1':
                m = torso[int(row[col['seq']])]
                self.assertAlmostEqual(float(row[col['confidence']]), m.confidence, places=4)
        # on the frames without a figure (every 7th) the track is held, with no segmentation behind it
        empty = [row for row in rows if int(row[col['seq']]) % 7 == 6]
        self.assertTrue(empty)
        self.assertTrue(all(row[col['state']] != 'tracked' and float(row[col['segments']]) == 0.0 for row in empty))

    def test_bad_confidence_model_is_a_clear_error(self):
        bad = os.path.join(self.tmp, 'bad_model.yaml')
        with open(bad, 'w') as f:
            f.write('%YAML:1.0\n---\nnames: [ "x" ]\nmean: [ 0 ]\nscale: [ 1 ]\nweights: [ 0 ]\nbias: 0\n')
        r = self.run_tool('--input', self.walk, '--output', os.path.join(self.tmp, 'm.bag'), '--confidence-model', bad)
        self.assertEqual(r.returncode, 1)
        self.assertIn('confidence model', r.stderr)
        r = self.run_tool('--input', self.walk, '--output', os.path.join(self.tmp, 'm.bag'), '--confidence-model',
                          os.path.join(self.pkg_dir, 'config', 'confidence_model.yaml'))
        self.assertEqual(r.returncode, 0, r.stderr)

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
        self.assertIn('--input IN ', r.stdout)
        self.assertIn('IN.bag', r.stdout)

    def test_bad_params_file_is_a_clear_error(self):
        params = os.path.join(self.tmp, 'bad.yaml')
        with open(params, 'w') as f:
            f.write('threshold: 999\n')
        r = self.run_tool('--input', self.walk, '--output', os.path.join(self.tmp, 'w.bag'), '--params', params)
        self.assertEqual(r.returncode, 1)
        self.assertIn('threshold', r.stderr)
        self.assertIn('outside', r.stderr)


    # ---- folders of PNGs and videos ---------------------------------------------------------------------
    def walk_frames(self, n, blank=()):
        frames = []
        for i in range(n):
            mono = bag_test_utils.figure(dx=i % 40 - 20)
            if i in blank:
                mono[:] = 0
            frames.append(mono)
        return frames

    def png_folder(self, name, frames, names=None):
        folder = os.path.join(self.tmp, name)
        os.makedirs(folder)
        names = names or ['%04d.png' % i for i in range(len(frames))]
        # Written in reverse so the directory order is not the name order.
        for fname, mono in reversed(list(zip(names, frames))):
            self.assertTrue(cv2.imwrite(os.path.join(folder, fname), mono))
        return folder

    def test_png_folder_in_name_order_with_stamps_from_fps_and_start(self):
        frames = self.walk_frames(12, blank=(3,))
        folder = self.png_folder('pngs', frames)
        with open(os.path.join(folder, 'README.txt'), 'w') as f:
            f.write('not an image\n')
        out = os.path.join(self.tmp, 'pngs.bag')
        r = self.run_tool('--input', folder, '--output', out, '--fps', '10', '--start', '5', '--frame-id', 'cam0',
                          '--debug')
        self.assertEqual(r.returncode, 0, r.stderr)
        records = self.read(out)
        torsos = [(m, t) for topic, m, t in records if topic == '/torso']
        debug = [m for topic, m, _ in records if topic == '/debug_image']
        self.assertEqual(len(torsos), 12)
        self.assertEqual(len(debug), 12)
        for i, (m, t) in enumerate(torsos):
            self.assertEqual(m.header.seq, i)
            self.assertEqual(m.header.frame_id, 'cam0')
            self.assertAlmostEqual(m.header.stamp.to_sec(), 5 + i / 10.0, places=6)
            self.assertEqual(t, m.header.stamp)
            if i == 3:
                self.assertEqual((m.box.width, m.confidence, m.torso_segment), (0, 0.0, -1), 'file 0003.png is blank')
            else:
                self.assertTrue(m.segments, 'frame %d has a figure but no segments' % i)
        self.assertEqual(debug[0].encoding, 'bgr8')
        self.assertIn('12 PNG files', r.stdout)
        self.assertIn('1 other entries ignored', r.stdout)
        self.assertIn('frames in:       12', r.stdout)

    def test_png_folder_default_fps_is_30_and_colour_and_16_bit_pngs_are_read(self):
        frames = self.walk_frames(4)
        folder = os.path.join(self.tmp, 'mixed')
        os.makedirs(folder)
        cv2.imwrite(os.path.join(folder, 'a.png'), frames[0])
        cv2.imwrite(os.path.join(folder, 'b.png'), cv2.cvtColor(frames[1], cv2.COLOR_GRAY2BGR))
        cv2.imwrite(os.path.join(folder, 'c.PNG'), cv2.cvtColor(frames[2], cv2.COLOR_GRAY2BGRA))
        cv2.imwrite(os.path.join(folder, 'd.png'), frames[3].astype(np.uint16) * 257)
        out = os.path.join(self.tmp, 'mixed.bag')
        r = self.run_tool('--input', folder, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        torsos = [m for _, m, _ in self.read(out, '/torso')]
        self.assertEqual(len(torsos), 4)
        self.assertEqual([round(m.header.stamp.to_sec() * 30) for m in torsos], [0, 1, 2, 3])
        self.assertEqual(torsos[0].header.frame_id, 'camera')
        self.assertTrue(all(m.segments for m in torsos), 'a grey, colour, colour+alpha or 16-bit PNG lost its figure')

    def test_unreadable_png_is_skipped_with_a_warning(self):
        folder = self.png_folder('broken', self.walk_frames(5))
        with open(os.path.join(folder, '0002.png'), 'wb') as f:
            f.write(b'\x89PNG\r\n\x1a\n truncated')
        out = os.path.join(self.tmp, 'broken.bag')
        r = self.run_tool('--input', folder, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn('skipped', r.stderr)
        self.assertIn('0002.png', r.stderr)
        self.assertIn('unreadable:      1', r.stdout)
        self.assertEqual([m.header.seq for _, m, _ in self.read(out, '/torso')], [0, 1, 3, 4])

    def test_folder_without_pngs_is_a_clear_error(self):
        folder = os.path.join(self.tmp, 'empty')
        os.makedirs(folder)
        out = os.path.join(self.tmp, 'empty.bag')
        r = self.run_tool('--input', folder, '--output', out)
        self.assertEqual(r.returncode, 1)
        self.assertIn('has no .png files', r.stderr)
        self.assertFalse(os.path.exists(out), 'an output was created for a failed run')

    def write_video(self, path, fourcc, frames, fps=30):
        h, w = frames[0].shape
        writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*fourcc), fps, (w, h))
        self.assertTrue(writer.isOpened(), 'OpenCV cannot write %s with %s' % (path, fourcc))
        for mono in frames:
            writer.write(cv2.cvtColor(mono, cv2.COLOR_GRAY2BGR))
        writer.release()

    def check_video(self, name, fourcc):
        video = os.path.join(self.tmp, name)
        self.write_video(video, fourcc, self.walk_frames(20, blank=(5,)))
        out = os.path.join(self.tmp, name + '.bag')
        r = self.run_tool('--input', video, '--output', out, '--debug')
        self.assertEqual(r.returncode, 0, r.stderr)
        torsos = [m for topic, m, _ in self.read(out) if topic == '/torso']
        self.assertEqual(len(torsos), 20)
        self.assertEqual([m.header.seq for m in torsos], list(range(20)))
        self.assertAlmostEqual(torsos[19].header.stamp.to_sec(), 19 / 30.0, places=6)
        self.assertEqual(torsos[5].torso_segment, -1, 'frame 5 of the video is black')
        self.assertEqual(torsos[5].box.width, 0)
        with_figure = [m for i, m in enumerate(torsos) if i != 5]
        self.assertTrue(all(m.segments for m in with_figure), 'compression noise or decoding lost the figure')
        self.assertGreater(sum(1 for m in with_figure if m.box.width > 0), 10)
        self.assertIn('video', r.stdout)

    def test_avi_video(self):
        self.check_video('walk.avi', 'MJPG')

    def test_mp4_video(self):
        self.check_video('walk.mp4', 'mp4v')

    def test_file_that_is_neither_bag_nor_video_is_a_clear_error(self):
        junk = os.path.join(self.tmp, 'junk.avi')
        with open(junk, 'w') as f:
            f.write('not a video\n')
        out = os.path.join(self.tmp, 'junk_out.bag')
        r = self.run_tool('--input', junk, '--output', out)
        self.assertEqual(r.returncode, 1)
        self.assertIn('as a video', r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_missing_input_without_bag_extension_is_a_clear_error(self):
        r = self.run_tool('--input', os.path.join(self.tmp, 'frames_nope'), '--output', os.path.join(self.tmp, 'n.bag'))
        self.assertEqual(r.returncode, 1)
        self.assertIn('no such file or folder', r.stderr)

    def test_bad_fps_and_start_exit_2(self):
        folder = self.png_folder('fps', self.walk_frames(2))
        for args in (['--fps', '0'], ['--fps', '-5'], ['--fps', 'abc'], ['--fps', 'nan'], ['--fps'],
                     ['--start', '-1'], ['--start', '1x']):
            r = self.run_tool('--input', folder, '--output', os.path.join(self.tmp, 'f.bag'), *args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn('usage:', r.stderr, args)
            self.assertIn(args[0], r.stderr.splitlines()[0], args)

    def test_help_explains_the_inputs(self):
        r = self.run_tool('--help')
        self.assertEqual(r.returncode, 0)
        for words in ('folder of .png files', 'VideoCapture', '--fps F', '--start S', '--frame-id', 'Exit status'):
            self.assertIn(words, r.stdout)

if __name__ == '__main__':
    rostest.rosrun(PKG, 'track_bag', TrackBag, sys.argv)
