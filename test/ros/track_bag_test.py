#!/usr/bin/python3
"""rostest: the offline tool track_bag on drawn bags, folders of PNGs, videos, the committed demo bag, and bad input."""
import os
import resource
import shutil
import signal
import stat
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib
import bz2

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

    def run_tool_measured(self, *args):
        """run_tool under /usr/bin/time: the result and the process's peak RSS [kB] (time's last stderr line)."""
        r = subprocess.run(['/usr/bin/time', '-f', 'maxrss_kb=%M', self.exe] + list(args), stdin=subprocess.DEVNULL,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=180)
        return r, int(r.stderr.strip().splitlines()[-1].split('=')[1])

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
        self.assertEqual(r.returncode, 2)
        self.assertIn('threshold = 999 is outside [1, 254]', r.stderr)

    def test_hostile_params_files_exit_2_naming_key_and_value_and_write_nothing(self):
        cases = [
            ('sigma: 2.0\nthreshold: 90\nsigma: 3.0\n', "duplicate key 'sigma' (lines 1 and 3)"),
            ('[' * 50000, 'nested'),
            ('threshold: 4294967496\n', 'threshold = 4294967496 is outside [1, 254]'),
            ('window_size: 2147483648\n', 'window_size = 2147483648 is outside [1, 100]'),
            ('run_quantile: .nan\n', 'run_quantile = .nan must be a finite number'),
            ('torso_top: 0.6\ntorso_bottom: 0.3\n', 'torso_top = 0.6 must be below torso_bottom = 0.3'),
        ]
        params = os.path.join(self.tmp, 'hostile.yaml')
        out = os.path.join(self.tmp, 'hostile_out.bag')
        for text, reason in cases:
            with open(params, 'w') as f:
                f.write(text)
            r = self.run_tool('--input', self.walk, '--output', out, '--params', params)
            self.assertEqual(r.returncode, 2, text[:40] + r.stderr)
            self.assertIn(reason, r.stderr)
            self.assertFalse(os.path.exists(out))
        with open(params, 'wb') as f:
            f.write(b'\xef\xbb\xbfthreshold: 90\n')  # a byte order mark is no part of the first key
        r = self.run_tool('--input', self.walk, '--output', out, '--params', params)
        self.assertEqual(r.returncode, 0, r.stderr)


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

    def test_a_png_file_that_is_not_a_png_is_skipped_before_any_decoder_sees_it(self):
        # fuzz_track_bag_png's find: 'DICM' at byte 128 made cv::imread hand the file to its DICOM decoder, which
        # aborted the process (an assertion in gdcm): exit 134 and nothing written.
        folder = self.png_folder('dicom', self.walk_frames(4))
        found = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'fuzz', 'regressions',
                             'fuzz_track_bag_png', 'dicom_magic_aborts_in_gdcm.png')
        shutil.copy(found, os.path.join(folder, '0001.png'))
        out = os.path.join(self.tmp, 'dicom.bag')
        r = self.run_tool('--input', folder, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("0001.png' is not a PNG", r.stderr)
        self.assertIn('unreadable:      1', r.stdout)
        self.assertEqual([m.header.seq for _, m, _ in self.read(out, '/torso')], [0, 2, 3])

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
        for words in ('folder of .png files', 'VideoCapture', '--fps F', '--start S', '--frame-id', 'Exit status',
                      '--keep-partial', 'temporary', 'size limit'):
            self.assertIn(words, r.stdout)

    # ---- issue 19: output that cannot be written, output = input, stamps out of range, PNG bombs, corrupted bags ----
    def assert_no_output(self, out):
        self.assertFalse(os.path.exists(out), 'a failed run left %s' % out)
        d, name = os.path.split(out)
        left = [f for f in os.listdir(d) if f.startswith('.' + name + '.')]
        self.assertEqual(left, [], 'a failed run left its temporary file')

    def test_unwritable_output_is_a_clear_error_not_a_crash(self):
        fifo = os.path.join(self.tmp, 'out.fifo')
        os.mkfifo(fifo)
        plain = os.path.join(self.tmp, 'plain.txt')
        with open(plain, 'w') as f:
            f.write('x')
        for out, reason in (('/dev/full', 'not a regular file'), (fifo, 'not a regular file'),
                            (self.tmp, 'is a folder'),
                            (os.path.join(self.tmp, 'no_such_dir', 'o.bag'), 'No such file or directory'),
                            (os.path.join(plain, 'o.bag'), 'Not a directory')):
            r = self.run_tool('--input', self.walk, '--output', out)
            self.assertEqual(r.returncode, 1, (out, r.stderr))
            self.assertNotIn('terminate called', r.stderr, out)
            self.assertIn("error: cannot write output bag '%s'" % out, r.stderr, out)
            self.assertIn(reason, r.stderr, out)
        self.assertTrue(stat.S_ISFIFO(os.stat(fifo).st_mode), 'the FIFO was replaced')

    def test_disk_filling_up_mid_run_is_a_clear_error_and_leaves_no_partial_bag(self):
        # RLIMIT_FSIZE with SIGXFSZ ignored: a write past 500 kB fails (EFBIG) like a full disk (ENOSPC).
        def limit():
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (500000, 500000))

        for keep in (False, True):
            out = os.path.join(self.tmp, 'full%d.bag' % keep)
            args = [self.exe, '--input', self.walk, '--output', out, '--debug'] + (['--keep-partial'] if keep else [])
            r = subprocess.run(args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               universal_newlines=True, timeout=180, preexec_fn=limit, restore_signals=False)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertNotIn('terminate called', r.stderr)
            self.assertIn("error: cannot write output bag '%s'" % out, r.stderr)
            self.assertIn('File too large', r.stderr)
            if keep:
                self.assertTrue(os.path.exists(out), '--keep-partial did not keep the partial bag')
                self.assertEqual([f for f in os.listdir(self.tmp) if f.startswith('.full1.bag.')], [])
            else:
                self.assert_no_output(out)

    def test_output_that_is_an_input_exits_2_and_touches_nothing(self):
        folder = self.png_folder('self_pngs', self.walk_frames(6))
        victim = os.path.join(folder, '0005.png')
        with open(victim, 'rb') as f:
            before = f.read()
        link = os.path.join(self.tmp, 'walk_link.bag')
        os.link(self.walk, link)
        with open(self.walk, 'rb') as f:
            walk_before = f.read()
        for args in (['--input', folder, '--output', victim],
                     ['--input', folder + '/', '--output', os.path.join(folder, '.', '0005.png')],
                     ['--input', self.walk, '--output', os.path.join(self.tmp, '.', 'walk.bag')],
                     ['--input', self.walk, '--output', link]):
            r = self.run_tool(*args)
            self.assertEqual(r.returncode, 2, (args, r.stderr))
            self.assertIn('must never be one of the inputs', r.stderr, args)
        with open(victim, 'rb') as f:
            self.assertEqual(f.read(), before, 'the input PNG was overwritten')
        with open(self.walk, 'rb') as f:
            self.assertEqual(f.read(), walk_before, 'the input bag was overwritten')

    def test_stamps_beyond_ros_time_are_rejected_before_the_run(self):
        folder = self.png_folder('tiny_fps', self.walk_frames(12))
        out = os.path.join(self.tmp, 'tiny_fps.bag')
        for args in (['--fps', '1e-9'], ['--start', '4e9', '--fps', '1e-8'], ['--fps', '1e-9', '--max-frames', '6']):
            r = self.run_tool('--input', folder, '--output', out, *args)
            self.assertEqual(r.returncode, 2, (args, r.stderr))
            self.assertIn('beyond ROS time', r.stderr, args)
            self.assertNotIn('partial', r.stderr, args)
            self.assert_no_output(out)
        # 1e-9 fps is fine for 4 frames (last stamp 3e9 s).
        r = self.run_tool('--input', folder, '--output', out, '--fps', '1e-9', '--max-frames', '4')
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(self.read(out, '/torso')), 4)

    def test_png_larger_than_the_size_limit_is_refused_from_its_header_before_decoding(self):
        folder = self.png_folder('bomb', self.walk_frames(4))
        # A real decompression bomb: 16000x16000 1-bit grey (256 Mpx once decoded to mono8), ~30 KB.
        w = h = 16000
        row = b'\x00' + b'\x00' * (w // 8)
        def chunk(kind, data):
            return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data) & 0xffffffff)
        png = (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 1, 0, 0, 0, 0)) +
               chunk(b'IDAT', zlib.compress(row * h, 9)) + chunk(b'IEND', b''))
        with open(os.path.join(folder, '0001.png'), 'wb') as f:
            f.write(png)
        out = os.path.join(self.tmp, 'bomb.bag')
        r, maxrss = self.run_tool_measured('--input', folder, '--output', out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn('0001.png', r.stderr)
        self.assertIn('16000x16000', r.stderr)
        self.assertIn('not decoded', r.stderr)
        self.assertIn('unreadable:      1', r.stdout)
        self.assertEqual([m.header.seq for _, m, _ in self.read(out, '/torso')], [0, 2, 3])
        self.assertLess(maxrss, 250000, 'track_bag used %d kB: the PNG was decoded' % maxrss)

    def test_corrupted_bag_message_is_named_and_leaves_no_partial_output(self):
        path = os.path.join(self.tmp, 'corrupt.bag')
        with rosbag.Bag(path, 'w') as bag:
            for i in range(6):
                stamp = rospy.Time(100 + i)
                bag.write('/silhouette', bag_test_utils.image_msg(bag_test_utils.figure(), stamp, i), stamp)
        with open(path, 'rb') as f:
            original = f.read()
        data = bytearray(original)
        # Message 3: after its encoding string come is_bigendian (1 byte), step (4) and the data length (4).
        pos, marker = -1, b'\x05\x00\x00\x00mono8'
        for _ in range(4):
            pos = data.index(marker, pos + 1)
        length_at = pos + len(marker) + 5
        (length,) = struct.unpack('<I', bytes(data[length_at:length_at + 4]))
        self.assertEqual(length, 160 * 120)
        data[length_at:length_at + 4] = struct.pack('<I', length + 10000000)  # 10 MB past the record's end
        with open(path, 'wb') as f:
            f.write(data)
        out = os.path.join(self.tmp, 'corrupt_out.bag')
        r = self.run_tool('--input', path, '--output', out)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("message 3 (counting from 0) on '/silhouette'", r.stderr)
        self.assertIn('103.000000000', r.stderr)
        self.assertNotIn('terminate called', r.stderr)
        self.assert_no_output(out)
        r = self.run_tool('--input', path, '--output', out, '--keep-partial')
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertEqual([m.header.seq for _, m, _ in self.read(out, '/torso')], [0, 1, 2])
        # A corrupted record header: message 2's op (0x02, message data) made 0x09.
        with open(path, 'wb') as f:
            f.write(original)
        pos = -1
        for _ in range(3):
            pos = original.index(b'op=\x02', pos + 1)
        with open(path, 'r+b') as f:
            f.seek(pos + 3)
            f.write(b'\x09')
        out2 = os.path.join(self.tmp, 'corrupt_header_out.bag')
        r = self.run_tool('--input', path, '--output', out2)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("message 2 (counting from 0) on '/silhouette'", r.stderr)
        self.assertNotIn('terminate called', r.stderr)
        self.assert_no_output(out2)

    def test_bag_whose_record_lengths_reach_past_its_end_is_refused_before_rosbag_reads_it(self):
        # Found by fuzz_track_bag_bag (issue 19): track_bag of main crashed on it (SIGSEGV); a record length of
        # 0xFFFFFFFF made rosbag allocate 4 GB. A 4 GB chunk claim on a valid bag is the second case.
        # The second found input: a record inside an uncompressed chunk whose header reaches past the chunk
        # (a heap-buffer-overflow in rosbag's header parser under ASan; SIGSEGV of main's track_bag).
        out = os.path.join(self.tmp, 'fuzzed_out.bag')
        for name in ('connection_header_claims_4gb.bag', 'chunk_record_header_field_past_its_header.bag'):
            found = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'fuzz', 'regressions',
                                 'fuzz_track_bag_bag', name)
            r = self.run_tool('--input', found, '--output', out)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn('beyond the end of the', r.stderr)
            self.assert_no_output(out)
        path = os.path.join(self.tmp, 'chunk_claims_4gb.bag')
        with rosbag.Bag(path, 'w', compression=rosbag.Compression.LZ4) as bag:
            bag.write('/silhouette', bag_test_utils.image_msg(bag_test_utils.figure(), rospy.Time(100), 0),
                      rospy.Time(100))
        with open(path, 'rb') as f:
            data = bytearray(f.read())
        at = data.index(b'size=') + 5
        data[at:at + 4] = struct.pack('<I', 0xFFFFFFF0)
        with open(path, 'wb') as f:
            f.write(bytes(data))
        r = self.run_tool('--input', path, '--output', out)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn('is a chunk claiming 4294967280 bytes uncompressed', r.stderr)
        self.assertNotIn('terminate called', r.stderr)
        self.assert_no_output(out)

    def test_bag_message_whose_image_data_claims_4gb_is_named_without_allocating_it(self):
        # Found by fuzz_track_bag_bag (issue 19, libFuzzer out-of-memory): message 1's Image.data length is
        # 0xFFFFFFBF in a 240-byte message; ros::serialization resized the vector to it (4 GB zeroed, 11 s) before
        # its "Buffer Overrun".
        found = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'fuzz', 'regressions',
                             'fuzz_track_bag_bag', 'image_data_length_claims_4gb.bag')
        out = os.path.join(self.tmp, 'data_4gb_out.bag')
        r, maxrss = self.run_tool_measured('--input', found, '--output', out)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("message 1 (counting from 0) on '/silhouette'", r.stderr)
        self.assertIn('its image data claims 4294967231 bytes, beyond the end of the 240-byte message', r.stderr)
        self.assertNotIn('terminate called', r.stderr)
        self.assert_no_output(out)
        self.assertLess(maxrss, 250000, 'track_bag used %d kB: the claimed data was allocated' % maxrss)

    def test_position_params_move_the_3d_centre_and_a_bad_file_or_one_without_depth_is_refused(self):
        # --position-params (default config/depth_position.yaml, as depth_pipeline.launch) reaches torsoPosition:
        # a lower centre_row gives a higher centre (optical y points down) for the same boxes.
        path = os.path.join(self.tmp, 'depth_rows.bag')
        bag_test_utils.write_depth_bag(path, frames=12)
        ys = {}
        for row in ('0.2', '0.8'):
            params = os.path.join(self.tmp, 'row_%s.yaml' % row)
            with open(params, 'w') as f:
                f.write('centre_row: %s\n' % row)
            out = os.path.join(self.tmp, 'rows_%s.bag' % row)
            r = self.run_tool('--input', path, '--output', out, '--depth-topic', '/camera/depth/image_raw',
                              '--camera-info-topic', '/camera/depth/camera_info', '--position-params', params)
            self.assertEqual(r.returncode, 0, r.stderr)
            ys[row] = {m.header.stamp.to_nsec(): m.position.y for _, m, _ in self.read(out, '/torso') if m.has_position}
        both = set(ys['0.2']) & set(ys['0.8'])
        self.assertTrue(both, 'no frame with a 3-D position')
        for stamp in both:
            self.assertLess(ys['0.2'][stamp], ys['0.8'][stamp])
        bad = os.path.join(self.tmp, 'bad_position.yaml')
        with open(bad, 'w') as f:
            f.write('centre_row: 7\n')
        out = os.path.join(self.tmp, 'bad_rows.bag')
        r = self.run_tool('--input', path, '--output', out, '--depth-topic', '/camera/depth/image_raw',
                          '--camera-info-topic', '/camera/depth/camera_info', '--position-params', bad)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn('centre_row', r.stderr)
        self.assert_no_output(out)
        r = self.run_tool('--input', path, '--output', out, '--position-params', bad)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn('--position-params needs --depth-topic', r.stderr)

    def test_depth_bag_camera_info_whose_d_claims_4gb_is_named_without_allocating_it(self):
        # Issue 19: depth_input.cpp read --camera-info-topic with instantiate<CameraInfo>; ros::serialization
        # resizes D (float64[]) to its claimed length before checking the message holds it.
        path = os.path.join(self.tmp, 'depth.bag')
        bag_test_utils.write_depth_bag(path, frames=3)
        out = os.path.join(self.tmp, 'depth_out.bag')
        args = ['--input', path, '--output', out, '--depth-topic', '/camera/depth/image_raw',
                '--camera-info-topic', '/camera/depth/camera_info']
        r = self.run_tool(*args)
        self.assertEqual(r.returncode, 0, r.stderr)  # the intact bag is read
        self.assertEqual(len(self.read(out, '/torso')), 3)
        with open(path, 'rb') as f:
            data = bytearray(f.read())
        # Message 1's D: after its distortion_model string comes D's length (5 values).
        pos, marker = -1, b'\x09\x00\x00\x00plumb_bob'
        for _ in range(2):
            pos = data.index(marker, pos + 1)
        at = pos + len(marker)
        self.assertEqual(struct.unpack('<I', bytes(data[at:at + 4]))[0], 5)
        data[at:at + 4] = struct.pack('<I', 0x1FFFFFFF)  # 4 GB of doubles (8 * it still fits in 32 bits)
        with open(path, 'wb') as f:
            f.write(bytes(data))
        out = os.path.join(self.tmp, 'depth_d_4gb_out.bag')
        args[3] = out
        r, maxrss = self.run_tool_measured(*args)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("message 1 (counting from 0) on '/camera/depth/camera_info'", r.stderr)
        self.assertIn('its D (distortion) claims 536870911 values of 8 bytes, beyond the end of the', r.stderr)
        self.assertNotIn('terminate called', r.stderr)
        self.assert_no_output(out)
        self.assertLess(maxrss, 250000, 'track_bag used %d kB: the claimed D was allocated' % maxrss)

    def test_message_record_in_a_compressed_chunk_claiming_400mb_is_refused_before_rosbag_reads_it(self):
        # Issue 19: the records inside a bz2/lz4 chunk were not walked; rosbag reads a message record there
        # without a bounds check, so a data length of 400 MB had track_bag allocate 400 MB for the copy and rosbag
        # memcpy that much out of its 60 KB chunk buffer (SIGSEGV, exit 139).
        path = os.path.join(self.tmp, 'bz2_record_400mb.bag')
        with rosbag.Bag(path, 'w', compression=rosbag.Compression.BZ2) as bag:
            for i in range(3):
                stamp = rospy.Time(100 + i)
                bag.write('/silhouette', bag_test_utils.image_msg(bag_test_utils.figure(), stamp, i), stamp)
        with open(path, 'rb') as f:
            data = bytearray(f.read())

        def records(buf, pos):  # (start, header length, data length, op) of each record from pos on
            while pos < len(buf):
                (hlen,) = struct.unpack_from('<I', buf, pos)
                (dlen,) = struct.unpack_from('<I', buf, pos + 4 + hlen)
                op = buf[buf.index(b'op=', pos + 4, pos + 4 + hlen) + 3]
                yield pos, hlen, dlen, op
                pos += 8 + hlen + dlen

        top = list(records(data, data.index(b'\n') + 1))
        start, hlen, dlen, _ = next(r for r in top if r[3] == 5)  # the one chunk
        raw = bytearray(bz2.decompress(bytes(data[start + 8 + hlen:start + 8 + hlen + dlen])))
        mstart, mhlen, mdlen, _ = [r for r in records(raw, 0) if r[3] == 2][1]  # message 1's record
        self.assertEqual(mdlen, 19248)
        struct.pack_into('<I', raw, mstart + 4 + mhlen, 400 << 20)
        packed = bz2.compress(bytes(raw))
        data[start + 4 + hlen:start + 8 + hlen + dlen] = struct.pack('<I', len(packed)) + packed
        # What follows the chunk moved: the bag header's index_pos (its first field after the chunks).
        at = data.index(b'index_pos=') + len(b'index_pos=')
        (index_pos,) = struct.unpack_from('<Q', data, at)
        struct.pack_into('<Q', data, at, index_pos + len(packed) - dlen)
        with open(path, 'wb') as f:
            f.write(bytes(data))
        out = os.path.join(self.tmp, 'bz2_record_400mb_out.bag')
        r, maxrss = self.run_tool_measured('--input', path, '--output', out)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn('of the bz2 chunk at byte', r.stderr)
        self.assertIn('(decompressed) claims 419430400 bytes of data, beyond the end of the chunk', r.stderr)
        self.assert_no_output(out)
        self.assertLess(maxrss, 250000, 'track_bag used %d kB: the claimed message was allocated' % maxrss)

if __name__ == '__main__':
    rostest.rosrun(PKG, 'track_bag', TrackBag, sys.argv)
