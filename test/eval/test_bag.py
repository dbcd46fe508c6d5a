"""Bag round trip and the evaluation tool end to end, with a stand-in tracker of known error.
Needs rosbag and the built torso_tracker messages (source the workspace's setup.bash)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, '..', '..', 'scripts')
sys.path.insert(0, SCRIPTS)
from torso_eval import sequences  # noqa: E402

try:
    from torso_eval import rosio
    rosio.require()
    HAVE_ROS = True
except SystemExit:
    HAVE_ROS = False


@unittest.skipUnless(HAVE_ROS, 'torso_tracker messages not importable: source the workspace setup.bash')
class BagEndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.spec = sequences.SequenceSpec('t_dance', 'dance', 40, 9, 'drop:0.1', 160, 120)
        cls.frames = list(sequences.frames(cls.spec))
        cls.bag = os.path.join(cls.tmp.name, 't_dance.bag')
        rosio.write_bag(cls.bag, cls.frames, {'name': 't_dance', 'corrupt': 'drop:0.1'})

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_ground_truth_messages(self):
        data = rosio.read_topics(self.bag, [rosio.IMAGE_TOPIC, rosio.TRUTH_TOPIC, rosio.INFO_TOPIC])
        imgs, truths = data[rosio.IMAGE_TOPIC], data[rosio.TRUTH_TOPIC]
        self.assertEqual(len(imgs), 40)
        self.assertEqual(json.loads(data[rosio.INFO_TOPIC][0].data)['corrupt'], 'drop:0.1')
        for (i, img, t), im, gt in zip(self.frames, imgs, truths):
            self.assertEqual((im.header.seq, im.header.stamp, im.header.frame_id),
                             (gt.header.seq, gt.header.stamp, gt.header.frame_id))
            self.assertEqual((im.header.seq, im.header.frame_id), (i, 'camera'))
            self.assertEqual(im.header.stamp.to_nsec() - sequences.START_SECS * 10 ** 9, i * 10 ** 9 // 30)
            self.assertEqual((im.encoding, im.width, im.height), ('mono8', 160, 120))
            self.assertTrue((rosio.image_array(im) == img).all())
            self.assertEqual(list(rosio.box_tuple(gt.box)), t['torso_box'])
            if t['torso_present']:
                self.assertEqual((gt.torso_segment, gt.segments[0].label), (0, 'torso'))
                self.assertAlmostEqual(gt.confidence, t['visible_fraction'], places=5)
                self.assertLessEqual({s.label for s in gt.segments[1:]}, {'head', 'arm', 'leg'})
            else:
                self.assertEqual(gt.torso_segment, -1)
        self.assertTrue(any(t['dropped'] for _, _, t in self.frames))   # the test covers empty frames

    def test_evaluate_with_shifted_truth(self):
        out = os.path.join(self.tmp.name, 'eval')
        fake = os.path.join(HERE, 'fake_track_bag.py')
        proc = subprocess.run([sys.executable, os.path.join(SCRIPTS, 'evaluate'), '--bags', self.bag,
                               '--out', out, '--track-bag', fake, '--min-iou', '0.1'],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(proc.returncode, 0, proc.stdout)
        with open(os.path.join(out, 'summary.json')) as f:
            s = json.load(f)['sequences'][0]['scores']['tracker']
        # The stand-in reports each true box moved 4 px right: IoU (w - 4) / (w + 4), centre error 4 / h.
        vis = [t for _, _, t in self.frames if t['torso_present'] and t['visible_fraction'] >= 0.5]
        ious = [(t['torso_box'][2] - 4) / (t['torso_box'][2] + 4) for t in vis]
        errs = [4 / t['torso_box'][3] for t in vis]
        self.assertEqual(s['visible_frames'], len(vis))
        self.assertAlmostEqual(s['mean_iou'], sum(ious) / len(ious), places=9)
        self.assertAlmostEqual(s['centre_error'], sum(errs) / len(errs), places=9)
        self.assertAlmostEqual(s['success'], sum(v >= 0.5 for v in ious) / len(ious), places=9)
        # no-figure frames get an empty box from the stand-in: all handled
        self.assertEqual(s['absent_ok'], 1.0)
        for name in ('t_dance_iou.png', 't_dance_sheet.png'):
            self.assertGreater(os.path.getsize(os.path.join(out, 'plots', name)), 1000)

    def test_floor_fails(self):
        out = os.path.join(self.tmp.name, 'eval_floor')
        proc = subprocess.run([sys.executable, os.path.join(SCRIPTS, 'evaluate'), '--bags', self.bag,
                               '--out', out, '--track-bag', os.path.join(HERE, 'fake_track_bag.py'),
                               '--min-iou', '0.99'], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(proc.returncode, 1, proc.stdout)
        self.assertIn('below the floor', proc.stdout)

    def test_readme_section(self):
        readme = os.path.join(self.tmp.name, 'README.md')
        with open(readme, 'w') as f:
            f.write('# x\n\n<!-- accuracy:begin -->\nold\n<!-- accuracy:end -->\n\nafter\n')
        out = os.path.join(self.tmp.name, 'eval_readme')
        proc = subprocess.run([sys.executable, os.path.join(SCRIPTS, 'evaluate'), '--bags', self.bag,
                               '--out', out, '--skip-tracker', '--readme', readme],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(proc.returncode, 0, proc.stdout)
        with open(readme) as f:
            text = f.read()
        self.assertNotIn('old', text)
        self.assertIn('| corrupted | CSRT |', text)
        self.assertTrue(text.endswith('<!-- accuracy:end -->\n\nafter\n'))


@unittest.skipUnless(HAVE_ROS, 'torso_tracker messages not importable: source the workspace setup.bash')
class SceneBag(unittest.TestCase):
    """/torsos_ground_truth of a corrupted three-person scene (dropped frames included)."""
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.frames = list(sequences.frames(sequences.SequenceSpec('t3', 'three_people', 30, 8, 'drop:0.15', 160, 120)))
        cls.bag = os.path.join(cls.tmp.name, 't3.bag')
        rosio.write_bag(cls.bag, cls.frames, {'name': 't3'})

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_round_trip(self):
        data = rosio.read_topics(self.bag, [rosio.IMAGE_TOPIC, rosio.TRUTH_TOPIC, rosio.TRUTHS_TOPIC])
        self.assertEqual([len(data[t]) for t in data], [30, 30, 30])
        self.assertTrue(any(t['dropped'] for _, _, t in self.frames))
        for (i, _, t), im, one, many in zip(self.frames, *data.values()):
            self.assertEqual((many.header.seq, many.header.stamp), (im.header.seq, im.header.stamp))
            present = [p for p in t['persons'] if p['figure_present']]
            self.assertEqual([m.track_id for m in many.torsos], [p['id'] for p in present])
            self.assertEqual(many.primary, 0 if present and present[0]['id'] == 1 else -1)
            for m, p in zip(many.torsos, present):
                self.assertEqual((m.state, m.age, m.missed), ('tracked', 0, 0))
                self.assertEqual(list(rosio.box_tuple(m.box)), p['torso_box'])
                self.assertEqual(list(rosio.box_tuple(m.figure_box)), p['figure_box'])
                self.assertAlmostEqual(m.confidence, p['visible_fraction'], places=5)
                self.assertEqual([s.label for s in m.segments], ['torso'] if p['torso_present'] else [])
                self.assertEqual(m.torso_segment, 0 if p['torso_present'] else -1)
                if p['torso_present']:
                    pts = [(q.x, q.y) for q in m.segments[0].polygon.points]
                    np.testing.assert_allclose(pts, p['torso_polygon'], atol=1e-4)
            # /torso_ground_truth stays person 1's
            self.assertEqual(list(rosio.box_tuple(one.box)), t['persons'][0]['torso_box'])


if __name__ == '__main__':
    unittest.main()
