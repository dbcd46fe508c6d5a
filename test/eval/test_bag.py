"""Bag round trip and the evaluation tool end to end, with a stand-in tracker of known error.
Needs rosbag and the built torso_tracker messages (source the workspace's setup.bash)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import cv2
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
        cls.frames = list(sequences.labelled_frames(cls.spec))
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
        for (i, img, t, _), im, gt in zip(self.frames, imgs, truths):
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
        self.assertTrue(any(t['dropped'] for _, _, t, _ in self.frames))   # the test covers empty frames

    def test_evaluate_with_shifted_truth(self):
        # The stand-in reports each true box moved 4 px right and, with --halves, the two halves of the
        # image as segments; a second, thesis variant leaves them unlabelled (fake_track_bag.py).
        out = os.path.join(self.tmp.name, 'eval')
        fake = os.path.join(HERE, 'fake_track_bag.py') + ' --halves'
        want = halves_scores([lab['parts'] for _, _, _, lab in self.frames])
        proc = evaluate('--bags', self.bag, '--out', out, '--track-bag', fake, '--min-iou', '0.1',
                        '--variants', 'default,thesis', '--min-label-accuracy', '%.4f' % (want['label_accuracy'] - 0.01),
                        '--min-torso-isolated', '0', '--min-purity', '%.4f' % (want['purity'] - 0.01))
        self.assertEqual(proc.returncode, 0, proc.stdout)
        for what in ('purity', 'label accuracy', 'torso isolated'):
            self.assertIn('ok: pooled %s' % what, proc.stdout)
        with open(os.path.join(out, 'summary.json')) as f:
            summary = json.load(f)
        s = summary['sequences'][0]['scores']['tracker']
        # Box: IoU (w - 4) / (w + 4), centre error 4 / h.
        vis = [t for _, _, t, _ in self.frames if t['torso_present'] and t['visible_fraction'] >= 0.5]
        ious = [(t['torso_box'][2] - 4) / (t['torso_box'][2] + 4) for t in vis]
        errs = [4 / t['torso_box'][3] for t in vis]
        self.assertEqual(s['visible_frames'], len(vis))
        self.assertAlmostEqual(s['mean_iou'], sum(ious) / len(ious), places=9)
        self.assertAlmostEqual(s['centre_error'], sum(errs) / len(errs), places=9)
        self.assertAlmostEqual(s['success'], sum(v >= 0.5 for v in ious) / len(ious), places=9)
        # no-figure frames get an empty box from the stand-in: all handled
        self.assertEqual(s['absent_ok'], 1.0)
        self.assertEqual(summary['sequences'][0]['scores']['thesis'], s)       # the same boxes
        for name in ('t_dance_iou.png', 't_dance_sheet.png', 'parts_strip.png'):
            self.assertGreater(os.path.getsize(os.path.join(out, 'plots', name)), 1000)
        # Pixel parts against the counts of halves_scores().
        seq = summary['sequences'][0]['pixel_parts']
        pooled = summary['pixel_parts']['aggregates']['corrupted']      # drop:0.1 is a corruption
        self.assertNotIn('clean', summary['pixel_parts']['aggregates'])
        for got in (seq['tracker']['scores'], pooled['tracker']):
            self.assertEqual(got['frames'], want['frames'])
            for key in ('purity', 'label_accuracy', 'torso_isolated', 'torso_segment_precision', 'coverage'):
                self.assertAlmostEqual(got[key], want[key], places=9, msg=key)
            self.assertAlmostEqual(got['iou']['torso'], want['iou_torso'], places=9)
            self.assertAlmostEqual(got['iou']['leg'], want['iou_leg'], places=9)
            self.assertEqual((got['iou']['head'], got['iou']['arm']), (0.0, 0.0))
        thesis = pooled['thesis']
        self.assertAlmostEqual(thesis['purity'], want['purity'], places=9)
        self.assertEqual(thesis['label_accuracy'], 0.0)
        self.assertAlmostEqual(thesis['torso_segment_precision'], want['right_precision'], places=9)
        self.assertFalse(summary['pixel_parts']['variants']['thesis']['labels_on'])
        self.assertAlmostEqual(thesis['box_mean_iou'], s['mean_iou'], places=9)
        with open(os.path.join(out, 'accuracy.md')) as f:
            md = f.read()
        self.assertIn('### Body parts (pixels)', md)
        self.assertIn('| **corrupted** | thesis | %d | %.3f | – |' % (want['frames'], want['purity']), md)
        self.assertIn('| **corrupted** | default | %d | %.3f | %.3f |' % (want['frames'], want['purity'],
                                                                       want['label_accuracy']), md)
        self.assertIn('| corrupted | torso_tracker, thesis variant |', md)
        self.assertIn('#### Confusion of the default variant, corrupted', md)
        self.assertEqual(summary['pixel_parts']['strip']['sequences'], ['t_dance'])
        self.assertEqual(os.listdir(os.path.join(out, 'tracks', 'thesis')), ['t_dance.bag'])

    def test_floor_fails(self):
        out = os.path.join(self.tmp.name, 'eval_floor')
        want = halves_scores([lab['parts'] for _, _, _, lab in self.frames])
        proc = evaluate('--bags', self.bag, '--out', out, '--track-bag', os.path.join(HERE, 'fake_track_bag.py') +
                        ' --halves', '--min-iou', '0.99', '--min-purity', '%.4f' % (want['purity'] + 0.01))
        self.assertEqual(proc.returncode, 1, proc.stdout)
        self.assertIn('below the floor 0.990', proc.stdout)
        self.assertIn('FAIL: pooled purity %.3f is below the floor' % want['purity'], proc.stdout)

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
class PartTopics(unittest.TestCase):
    """/parts_ground_truth and /persons_ground_truth as generate_sequences.py writes them."""
    def test_label_images_in_the_bag(self):
        from generate_sequences import write_sequence
        with tempfile.TemporaryDirectory() as tmp:
            for spec, scene in ((sequences.SequenceSpec('p1', 'genie', 12, 3, 'standard', 160, 120), False),
                                (sequences.SequenceSpec('p2', 'cross_two', 12, 3, 'drop:0.2', 160, 120), True)):
                bag, _ = write_sequence(spec, tmp, json_out=False, log=lambda _: None)
                want = list(sequences.labelled_frames(spec))
                data = rosio.read_topics(bag, [rosio.IMAGE_TOPIC, rosio.PARTS_TOPIC, rosio.PERSONS_TOPIC])
                self.assertEqual(len(data[rosio.PARTS_TOPIC]), 12)
                self.assertEqual(len(data[rosio.PERSONS_TOPIC]), 12 if scene else 0)
                for k, (im, parts) in enumerate(zip(data[rosio.IMAGE_TOPIC], data[rosio.PARTS_TOPIC])):
                    self.assertEqual(parts.header, im.header)
                    self.assertEqual((parts.encoding, parts.width, parts.height), ('mono8', 160, 120))
                    self.assertTrue(np.array_equal(rosio.image_array(parts), want[k][3]['parts']))
                    if scene:
                        people = data[rosio.PERSONS_TOPIC][k]
                        self.assertEqual(people.header, im.header)
                        self.assertTrue(np.array_equal(rosio.image_array(people), want[k][3]['persons']))


def evaluate(*args):
    return subprocess.run([sys.executable, os.path.join(SCRIPTS, 'evaluate')] + list(args),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def halves_scores(label_images):
    """The part scores fake_track_bag.py --halves must get, counted directly: segment 0 = the left half
    of the image (labelled torso), 1 = the right half (leg); figure pixels = part values 1..7."""
    n = purity = correct = isolated = torso_frames = frames = 0
    i_torso = u_torso = i_leg = u_leg = right = right_torso = 0
    for lab in label_images:
        figure = (lab >= 1) & (lab <= 7)
        if not figure.any():
            continue
        frames += 1
        left = np.zeros(lab.shape, bool)
        left[:, :lab.shape[1] // 2] = True
        torso, leg = figure & np.isin(lab, (1, 2)), figure & np.isin(lab, (6, 7))
        n += figure.sum()
        for half in (left, ~left):
            cells = [(figure & half & np.isin(lab, vals)).sum() for vals in ((1, 2), (3,), (4,), (5,), (6,), (7,))]
            purity += max(cells)
        correct += (torso & left).sum() + (leg & ~left).sum()
        i_torso += (torso & left).sum()
        u_torso += (torso | (figure & left)).sum()
        i_leg += (leg & ~left).sum()
        u_leg += (leg | (figure & ~left)).sum()
        right += (figure & ~left).sum()
        right_torso += (torso & ~left).sum()
        if torso.any():
            torso_frames += 1
            best = max((torso & h).sum() / float((torso | (figure & h)).sum()) for h in (left, ~left))
            isolated += best >= 0.6
    return {'frames': frames, 'purity': purity / n, 'label_accuracy': correct / n, 'coverage': 1.0,
            'iou_torso': i_torso / u_torso, 'iou_leg': i_leg / u_leg, 'torso_isolated': isolated / torso_frames,
            'torso_segment_precision': i_torso / float((figure_left_total(label_images))),
            'right_precision': right_torso / right}


def figure_left_total(label_images):
    return sum((((lab >= 1) & (lab <= 7))[:, :lab.shape[1] // 2]).sum() for lab in label_images)


@unittest.skipUnless(HAVE_ROS, 'torso_tracker messages not importable: source the workspace setup.bash')
class PartsDev(unittest.TestCase):
    def test_parts_dev_table(self):
        fake = os.path.join(HERE, 'fake_track_bag.py') + ' --halves'
        with tempfile.TemporaryDirectory() as tmp:
            proc = evaluate('--parts-dev', '--motions', 'dance', '--seeds', '9', '--frames', '6', '--width', '160',
                            '--height', '120', '--track-bag', fake, '--out', tmp)
            self.assertEqual(proc.returncode, 0, proc.stdout)
            with open(os.path.join(tmp, 'parts_dev.json')) as f:
                got = json.load(f)
            self.assertEqual(sorted(os.listdir(os.path.join(tmp, 'tracks', 'default'))),
                             ['dance_s9_clean.bag', 'dance_s9_standard.bag'])
        labels = {}
        for motion in ('dance',):
            for set_name, corruption in (('clean', 'none'), ('corrupted', 'standard')):
                spec = sequences.SequenceSpec('x', motion, 6, 9, corruption, 160, 120)
                labels[motion, set_name] = [lab['parts'] for _, _, _, lab in sequences.labelled_frames(spec)]
        for set_name in ('clean', 'corrupted'):
            want = halves_scores(labels['dance', set_name])
            pooled = got['variants']['default']['pooled'][set_name]
            self.assertEqual(pooled['frames'], want['frames'])
            for key in ('purity', 'label_accuracy', 'torso_segment_precision'):
                self.assertAlmostEqual(pooled[key], want[key], places=9, msg=key)
            self.assertAlmostEqual(pooled['iou']['torso'], want['iou_torso'], places=9)
            self.assertEqual(got['variants']['default']['motions']['dance/' + set_name]['purity'], pooled['purity'])
            self.assertIn('| **pooled** | %s | %d | %.3f | %.3f |' % (
                set_name, want['frames'], want['purity'], want['label_accuracy']), proc.stdout)

    def test_bad_arguments(self):
        # in this process (no interpreter start per case): evaluate's main() returns 2 or exits with 2
        import contextlib
        import importlib.machinery
        import importlib.util
        import io
        loader = importlib.machinery.SourceFileLoader('evaluate_script', os.path.join(SCRIPTS, 'evaluate'))
        ev = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
        loader.exec_module(ev)
        self.assertEqual(ev.parse_seeds('1-3,7,1000-1001'), [1, 2, 3, 7, 1000, 1001])
        for bad in ('5-2', '', 'x'):
            with self.assertRaises(ValueError):
                ev.parse_seeds(bad)
        # the thesis variant has its labels off, so its label columns are not scored
        self.assertEqual(ev.variant_params('thesis', None)[1:], (ev.THESIS_PARAMS, False))
        self.assertEqual(ev.variant_params('default', None)[1:], (None, True))
        counts = ev.parts.frame_counts(np.full((4, 4), 1, np.uint8), [('torso', [(0, 0), (3, 0), (3, 3), (0, 3)])], 0)
        self.assertEqual(ev.dev_row('m', 'clean', counts, [], False),
                         '| m | clean | 1 | 1.000 | – | 100% | – | – | – | – | 1.000 | 1.000 | 100% | – |')
        self.assertEqual(ev.dev_row('m', 'clean', counts, [], True),
                         '| m | clean | 1 | 1.000 | 1.000 | 100% | 1.000 | – | – | – | 1.000 | 1.000 | 100% | – |')
        with tempfile.TemporaryDirectory() as tmp:
            for args, code in ((['--parts-dev', '--motions', 'moonwalk'], 2), (['--parts-dev', '--seeds', '5-2'], 2),
                               (['--quick', '--variants', 'thesis'], 2), (['--quick', '--variants', 'default,kcf'], 2),
                               (['--quick', '--skip-tracker', '--min-purity', '0.5'], 2)):
                text = io.StringIO()
                with contextlib.redirect_stdout(text), contextlib.redirect_stderr(text):
                    try:
                        got = ev.main(args + ['--out', tmp])
                    except SystemExit as e:
                        got = e.code
                self.assertEqual(got, code, (args, text.getvalue()))
            self.assertEqual(os.listdir(tmp), [])            # nothing was generated or run


@unittest.skipUnless(HAVE_ROS, 'torso_tracker messages not importable: source the workspace setup.bash')
class SceneBag(unittest.TestCase):
    """/torsos_ground_truth of a corrupted three-person scene (dropped frames included), and evaluate's
    scores of several people against the stand-in's known errors (fake_track_bag.py)."""
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.frames = list(sequences.frames(sequences.SequenceSpec('t3', 'three_people', 30, 8, 'drop:0.15', 160, 120)))
        cls.bag = os.path.join(cls.tmp.name, 't3.bag')
        rosio.write_bag(cls.bag, cls.frames, {'name': 't3'})
        cls.cross = list(sequences.frames(sequences.SequenceSpec('t_cross', 'cross_two', 40, 7, 'none', 160, 120)))
        cls.cross_bag = os.path.join(cls.tmp.name, 't_cross.bag')
        rosio.write_bag(cls.cross_bag, cls.cross, {'name': 't_cross', 'corrupt': 'none'})
        single = list(sequences.frames(sequences.SequenceSpec('t_walk', 'walk_across', 12, 1, 'none', 160, 120)))
        cls.single_bag = os.path.join(cls.tmp.name, 't_walk.bag')
        rosio.write_bag(cls.single_bag, single, {'name': 't_walk', 'corrupt': 'none'})
        cls.single_visible = sum(t['visible_fraction'] >= 0.5 for _, _, t in single)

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


    def test_evaluate_several_people_with_known_errors(self):
        sys.path.insert(0, HERE)
        import fake_track_bag as fake                 # for its constants
        readme = os.path.join(self.tmp.name, 'README.md')
        with open(readme, 'w') as f:
            f.write('<!-- accuracy:begin -->\n<!-- accuracy:end -->\n')
        out = os.path.join(self.tmp.name, 'eval_cross')
        proc = evaluate('--bags', self.single_bag, self.cross_bag, '--out', out, '--readme', readme,
                        '--track-bag', os.path.join(HERE, 'fake_track_bag.py'), '--max-id-switches', '2')
        self.assertEqual(proc.returncode, 0, proc.stdout)
        with open(os.path.join(out, 'summary.json')) as f:
            summary = json.load(f)
        # The scene stays out of the single-person pools.
        self.assertEqual([r['name'] for r in summary['sequences']], ['t_walk'])
        self.assertEqual(summary['aggregates']['all']['tracker']['visible_frames'], self.single_visible)
        scene = summary['several_people']['sequences'][0]
        self.assertEqual((scene['name'], scene['persons']), ('t_cross', 2))
        s = scene['scores']['tracker']
        # By hand: every true box is reported shifted by 4 px, IoU (w - 4) / (w + 4), except person 2 in
        # DROP_P2 (IoU 0, a miss where visible); tracks 11 and 12 trade persons once (2 switches, and
        # the primary, track 11, changes person once); a confident corner box every FP_EVERY frames.
        vis, hid, misses = [], [], 0
        for i, _, t in self.cross:
            for p in t['persons']:
                w = p['torso_box'][2]
                self.assertGreaterEqual(w, 8)          # so a shifted box still matches (IoU >= 0.3)
                v = 0.0 if p['id'] == 2 and i in fake.DROP_P2 else (w - 4) / (w + 4)
                (vis if p['visible_fraction'] >= 0.5 else hid).append(v)
                misses += v == 0.0 and p['visible_fraction'] >= 0.5
        fps = len(range(0, len(self.cross), fake.FP_EVERY))
        self.assertGreater(misses, 0)
        self.assertTrue(hid)                            # the crossing hides person 2
        self.assertEqual((s['visible_pairs'], s['hidden_pairs']), (len(vis), len(hid)))
        self.assertAlmostEqual(s['mean_iou'], sum(vis) / len(vis), places=9)
        self.assertAlmostEqual(s['hidden_mean_iou'], sum(hid) / len(hid), places=9)
        self.assertEqual((s['misses'], s['false_positives'], s['id_switches'], s['primary_changes']),
                         (misses, fps, 2, 1))
        self.assertAlmostEqual(s['mota'], 1 - (misses + fps + 2) / len(vis), places=9)
        self.assertEqual(summary['several_people']['aggregates']['all']['tracker'], s)
        self.assertEqual(scene['per_person']['persons']['1']['switches'], [fake.SWAP_AT])
        self.assertIn('anthropometric', scene['scores'])
        with open(os.path.join(out, 'accuracy.md')) as f:
            self.assertIn('| t_cross | torso_tracker | 2 | %d |' % len(vis), f.read())
        with open(readme) as f:
            text = f.read()
        self.assertIn('### Several people', text)
        for link in ('t_cross_persons.png', 't_walk_parts.png', 'plots/parts.png'):
            self.assertIn(link, text)
            self.assertGreater(os.path.getsize(os.path.join(out, 'plots', os.path.basename(link))), 1000)

    def test_max_id_switches_fails(self):
        fake = os.path.join(HERE, 'fake_track_bag.py')
        proc = evaluate('--bags', self.cross_bag, '--out', os.path.join(self.tmp.name, 'eval_sw'),
                        '--track-bag', fake, '--max-id-switches', '1')
        self.assertEqual(proc.returncode, 1, proc.stdout)
        self.assertIn('FAIL: 2 identity switches', proc.stdout)
        # with no sequence of several people there is nothing to check: that fails too
        proc = evaluate('--bags', self.single_bag, '--out', os.path.join(self.tmp.name, 'eval_sw1'),
                        '--track-bag', fake, '--max-id-switches', '5')
        self.assertEqual(proc.returncode, 1, proc.stdout)
        self.assertIn('no sequence of several people', proc.stdout)


if __name__ == '__main__':
    unittest.main()
