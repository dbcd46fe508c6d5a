"""The generator: determinism, scaling, ground truth consistent with the silhouette."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts'))
from torso_eval import corrupt, metrics, sequences  # noqa: E402
from torso_eval.baselines import Anthropometric  # noqa: E402
from torso_eval.body import Pose, box_of_mask, render  # noqa: E402
from torso_eval.motions import MOTIONS, SCENES  # noqa: E402

import numpy as np  # noqa: E402


def run(motion, n=20, seed=3, spec='none', w=320, h=240):
    return list(sequences.frames(sequences.SequenceSpec('t', motion, n, seed, spec, w, h)))


class Rendering(unittest.TestCase):
    def test_binary_and_torso_inside_figure(self):
        for motion in MOTIONS:
            for _, sil, t in run(motion, 12):
                self.assertTrue(set(np.unique(sil)) <= {0, 255}, motion)
                if t['torso_present']:
                    x, y, w, h = t['torso_box']
                    # the torso is part of the clean silhouette: its box is mostly white
                    self.assertGreater((sil[y:y + h, x:x + w] > 0).mean(), 0.6, motion)
                    self.assertTrue(0.0 <= t['visible_fraction'] <= 1.0)

    def test_rest_pose_proportions(self):
        sil, t = render(Pose(ground=0.95, height=0.8), 320, 240)
        fx, fy, fw, fh = box_of_mask(sil)
        self.assertAlmostEqual(fh, 0.8 * 240, delta=3)          # the figure is as tall as asked
        x, y, w, h = t['torso_box']
        self.assertAlmostEqual(h / fh, 0.30, delta=0.02)        # neck base 0.82 to hips 0.53 of the height
        self.assertGreater(t['visible_fraction'], 0.9)          # arms at the sides barely cover it

    def test_profile_narrows_torso(self):
        _, front = render(Pose(ground=0.95), 320, 240)
        _, side = render(Pose(ground=0.95, yaw=90), 320, 240)
        self.assertLess(side['torso_box'][2], 0.7 * front['torso_box'][2])
        self.assertEqual(side['torso_box'][3], front['torso_box'][3])

    def test_sizes_scale(self):
        _, small = render(Pose(ground=0.95), 320, 240)
        _, big = render(Pose(ground=0.95), 640, 480)
        for a, b in zip(small['torso_box'], big['torso_box']):
            self.assertAlmostEqual(2 * a, b, delta=3)

    def test_arms_crossing_hide_the_torso(self):
        _, t = render(Pose(ground=0.95, arms={'r': (20, -45, 30), 'l': (20, -45, 30)}), 320, 240)
        self.assertLess(t['visible_fraction'], 0.75)

    def test_leaving_the_frame(self):
        _, t = render(Pose(x=1.6, ground=0.95), 320, 240)
        self.assertFalse(t['figure_present'])
        self.assertFalse(t['torso_present'])
        self.assertEqual(metrics.frame_class(t['torso_box'], t['visible_fraction']), 'absent')

    def test_anthropometric_fits_rest_pose(self):
        sil, t = render(Pose(x=0.4, ground=0.9, height=0.6), 320, 240)
        self.assertGreater(metrics.iou(Anthropometric()(sil), t['torso_box']), 0.9)


class Sequences(unittest.TestCase):
    def test_deterministic(self):
        a, b = run('dance', 15, 5, 'standard'), run('dance', 15, 5, 'standard')
        for (_, s1, t1), (_, s2, t2) in zip(a, b):
            self.assertTrue(np.array_equal(s1, s2))
            self.assertEqual(t1, t2)

    def test_seed_changes_sequence(self):
        a, b = run('genie', 5, 1), run('genie', 5, 2)
        self.assertFalse(all(np.array_equal(x[1], y[1]) for x, y in zip(a, b)))

    def test_motions_move(self):
        def boxes(motion):
            return np.array([t['torso_box'] for _, _, t in run(motion, MOTIONS[motion][1])], float)
        across = boxes('walk_across')
        self.assertGreater(across[-1, 0] - across[0, 0], 0.5 * 320)            # x translation
        towards = boxes('walk_towards')
        self.assertGreater(towards[-1, 3], 2 * towards[0, 3])                 # grows
        squat = boxes('squat')
        self.assertGreater(squat[:, 1].max() - squat[:, 1].min(), 0.1 * 240)   # y motion
        dance = [t for _, _, t in run('dance', MOTIONS['dance'][1])]
        self.assertFalse(dance[-1]['figure_present'])                          # leaves the frame

    def test_stamps_30hz(self):
        self.assertEqual(sequences.stamp_ns(30) - sequences.stamp_ns(0), 10 ** 9)
        self.assertEqual(sequences.stamp_ns(1) - sequences.stamp_ns(0), 33333333)


class Corruptions(unittest.TestCase):
    def setUp(self):
        self.sil, self.truth = render(Pose(ground=0.92), 320, 240)
        self.box = box_of_mask(self.sil)

    def corrupt(self, spec, frame=0, seed=1):
        return corrupt.apply(self.sil, [self.box], corrupt.parse(spec), seed, frame)

    def test_parse(self):
        self.assertEqual(corrupt.parse('holes:3,drop'), {'holes': 3, 'drop': 0.03})
        self.assertEqual(corrupt.parse('none'), {})
        self.assertIn('bars', corrupt.parse('standard'))
        with self.assertRaises(ValueError):
            corrupt.parse('sparkles')
        with self.assertRaises(ValueError):
            corrupt.parse('holes:many')

    def test_drop(self):
        img, dropped = self.corrupt('drop:1.0')
        self.assertTrue(dropped)
        self.assertEqual(img.max(), 0)
        truths = [t for _, _, t in run('walk_across', 10, 1, 'drop:1.0')]
        self.assertTrue(all(t['dropped'] and not t['figure_present'] and t['torso_box'] == [0, 0, 0, 0]
                            for t in truths))

    def test_blobs_and_bars_stay_away_from_figure(self):
        x, y, w, h = self.box
        for frame in range(10):
            img, _ = self.corrupt('blobs:3,bars:2', frame)
            added = (img > 0) & (self.sil == 0)
            # nothing is added within the margin (15 px at 240 rows) around the figure's box
            self.assertEqual(added[max(0, y - 15):y + h + 16, max(0, x - 15):x + w + 16].sum(), 0)
        self.assertGreater(sum(((self.corrupt('blobs:3', f)[0] > 0) & (self.sil == 0)).sum()
                               for f in range(10)), 0)

    def test_holes_inside_figure(self):
        removed = sum(((self.sil > 0) & (self.corrupt('holes:3', f)[0] == 0)).sum() for f in range(10))
        self.assertGreater(removed, 0)
        for f in range(10):
            self.assertEqual(((self.sil == 0) & (self.corrupt('holes:3', f)[0] > 0)).sum(), 0)

    def test_ragged_changes_only_the_outline(self):
        img, _ = self.corrupt('ragged:1.5')
        diff = img != self.sil
        self.assertGreater(diff.sum(), 0)
        far = np.ones_like(self.sil)
        x, y, w, h = self.box
        far[max(0, y - 10):y + h + 10, max(0, x - 10):x + w + 10] = 0
        self.assertEqual(diff[far > 0].sum(), 0)

    def test_salt_fraction(self):
        img, _ = self.corrupt('salt:0.01')
        self.assertAlmostEqual((img != self.sil).mean(), 0.01, delta=0.003)

    def test_composition_keeps_each_corruption(self):
        # adding salt does not change where the holes go
        holes, _ = self.corrupt('holes:3', 4)
        both, _ = self.corrupt('holes:3,salt:0.0', 4)
        self.assertTrue(np.array_equal(holes, both))


def scene(name, n=None, seed=107, spec='none', w=160, h=120):
    n = n or SCENES[name][1]
    return list(sequences.frames(sequences.SequenceSpec('t', name, n, seed, spec, w, h)))


def centre_x(person):
    x, _, w, _ = person['torso_box']
    return x + w / 2.0


class SeveralPeople(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cross = scene('cross_two')
        cls.three = scene('three_people')

    def alone(self, name, i, n, seed=107):
        """Each person's visible fraction rendered without the others."""
        func, _, persons, _ = SCENES[name]
        vs = [sequences.variation(seed, k) for k in range(persons)]
        return [(render(pose, 160, 120)[1]['visible_fraction'], depth) for pose, depth in func(i, n, vs)]

    def test_ids_stable(self):
        for frames in (self.cross, self.three):
            n = len(frames[0][2]['persons'])
            for _, _, t in frames:
                self.assertEqual([p['id'] for p in t['persons']], list(range(1, n + 1)))
                self.assertEqual(t['torso_box'], t['persons'][0]['torso_box'])     # top level = person 1
            for k in range(n):
                # each id stays on one figure: its torso moves a pixel or two a frame, never jumps
                xs = [centre_x(t['persons'][k]) for _, _, t in frames]
                self.assertLess(np.abs(np.diff(xs)).max(), 4, 'person %d' % (k + 1))

    def test_walkers_cross(self):
        for frames, (a, b) in ((self.cross, (0, 1)), (self.three, (0, 1)), (self.three, (0, 2))):
            first, last = frames[0][2]['persons'], frames[-1][2]['persons']
            self.assertLess(centre_x(first[a]), centre_x(first[b]) - 20)
            self.assertGreater(centre_x(last[a]), centre_x(last[b]) + 20)

    def test_front_figure_occludes_the_back_torso_in_the_middle_only(self):
        n = len(self.cross)
        drop = []
        for i, _, t in self.cross:
            (front, _), (back, back_depth) = self.alone('cross_two', i, n)
            self.assertEqual(back_depth, 1)
            # nothing stands in front of person 1; person 2 loses what person 1 covers
            self.assertEqual(t['persons'][0]['visible_fraction'], round(front, 4))
            drop.append(round(back, 4) - t['persons'][1]['visible_fraction'])
        self.assertTrue(all(d == 0 for d in drop[:40] + drop[-40:]), drop)
        self.assertGreater(max(drop), 0.5)
        self.assertLess(abs(int(np.argmax(drop)) - n / 2), 0.1 * n)
        hidden = [i for i, _, t in self.cross
                  if metrics.frame_class(t['persons'][1]['torso_box'], t['persons'][1]['visible_fraction']) == 'hidden'
                  and metrics.frame_class(t['torso_box'], self.alone('cross_two', i, n)[1][0]) == 'visible']
        self.assertTrue(hidden and all(0.35 * n < i < 0.65 * n for i in hidden), hidden)

    def test_three_people_unoccluded_at_the_ends(self):
        n = len(self.three)
        for i in list(range(5)) + list(range(n - 5, n)):
            t = self.three[i][2]
            self.assertEqual([p['visible_fraction'] for p in t['persons']],
                             [round(v, 4) for v, _ in self.alone('three_people', i, n)], i)

    def test_silhouette_is_the_union(self):
        func, _, persons, _ = SCENES['three_people']
        vs = [sequences.variation(107, k) for k in range(persons)]
        for i in (0, 43, 81, 120):
            union = np.zeros((120, 160), np.uint8)
            for pose, _ in func(i, len(self.three), vs):
                union |= render(pose, 160, 120)[0]
            self.assertTrue(np.array_equal(union, self.three[i][1]), i)

    def test_seed_changes_scene(self):
        other = scene('cross_two', 10, 5)
        self.assertFalse(all(np.array_equal(a[1], b[1]) for a, b in zip(self.cross[:10], other)))

    def test_corrupted_scene(self):
        frames = scene('three_people', 40, 208, 'blobs:3,bars:2,drop:0.2')
        again = scene('three_people', 40, 208, 'blobs:3,bars:2,drop:0.2')
        self.assertEqual([t for _, _, t in frames], [t for _, _, t in again])       # deterministic
        self.assertTrue(all(np.array_equal(x[1], y[1]) for x, y in zip(frames, again)))
        clean = scene('three_people', 40, 208)
        dropped = [i for i, _, t in frames if t['dropped']]
        self.assertTrue(dropped)
        for i in dropped:
            self.assertEqual(frames[i][1].max(), 0)
            self.assertTrue(all(not p['figure_present'] and p['torso_box'] == [0, 0, 0, 0]
                                for p in frames[i][2]['persons']))
        for (i, img, t), (_, sil, ct) in zip(frames, clean):
            if t['dropped']:
                continue
            added = (img > 0) & (sil == 0)
            for p in ct['persons']:
                # no blob or bar within the margin (15 px at 240 rows, 7 at 120) of any person's box
                x, y, w, h = p['figure_box']
                self.assertEqual(added[max(0, y - 7):y + h + 8, max(0, x - 7):x + w + 8].sum(), 0, i)

    def test_sets(self):
        quick = [s for s in sequences.quick_set() if s.motion in SCENES]
        self.assertEqual(len(quick), 1)
        self.assertEqual((sequences.persons(quick[0].motion), quick[0].width, quick[0].height), (2, 320, 240))
        self.assertLessEqual(quick[0].frames, 60)
        names = {s.name for s in sequences.standard_set()}
        self.assertLessEqual({m + v for m in SCENES for v in ('_clean', '_noisy')}, names)


if __name__ == '__main__':
    unittest.main()
