"""Calibration scores (issue 14) against values worked out by hand."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts'))
from torso_eval import calibration, nonperson  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402


class Auroc(unittest.TestCase):
    def test_perfect_and_reversed(self):
        self.assertEqual(calibration.auroc([0.1, 0.2, 0.8, 0.9], [0, 0, 1, 1]), 1.0)
        self.assertEqual(calibration.auroc([0.9, 0.8, 0.2, 0.1], [0, 0, 1, 1]), 0.0)

    def test_by_hand(self):
        # positives 0.8, 0.4; negatives 0.6, 0.2: pairs (0.8>0.6) (0.8>0.2) (0.4<0.6) (0.4>0.2) -> 3/4
        self.assertAlmostEqual(calibration.auroc([0.8, 0.4, 0.6, 0.2], [1, 1, 0, 0]), 0.75)

    def test_ties_count_half(self):
        # every score equal: 0.5; one tie among four pairs: (1 + 1 + 0.5 + 1) / 4
        self.assertAlmostEqual(calibration.auroc([0.5, 0.5, 0.5], [1, 0, 0]), 0.5)
        self.assertAlmostEqual(calibration.auroc([0.9, 0.5, 0.5, 0.1], [1, 1, 0, 0]), 3.5 / 4)

    def test_one_class_is_none(self):
        self.assertIsNone(calibration.auroc([0.1, 0.2], [1, 1]))
        self.assertIsNone(calibration.auroc([], []))


class BrierEce(unittest.TestCase):
    def test_brier_by_hand(self):
        # (0.9-1)^2 + (0.2-0)^2 + (0.6-0)^2 = 0.01 + 0.04 + 0.36 = 0.41, / 3
        self.assertAlmostEqual(calibration.brier([0.9, 0.2, 0.6], [1, 0, 0]), 0.41 / 3)
        self.assertIsNone(calibration.brier([], []))

    def test_ece_by_hand(self):
        # bin 0.1-0.2: confidences 0.15, 0.15, outcomes 0, 1 -> |0.15 - 0.5| = 0.35, weight 2/4;
        # bin 0.9-1.0: 0.95, 1.0 (1.0 goes to the last bin), outcomes 1, 1 -> |0.975 - 1| = 0.025, weight 2/4
        conf, right = [0.15, 0.15, 0.95, 1.0], [0, 1, 1, 1]
        self.assertAlmostEqual(calibration.ece(conf, right), 0.5 * 0.35 + 0.5 * 0.025)
        b = calibration.bins(conf, right)
        self.assertEqual([k for k, _, _ in b], [0, 2, 0, 0, 0, 0, 0, 0, 0, 2])
        self.assertIsNone(b[0][1])

    def test_calibrated_sample_has_small_ece(self):
        rng = np.random.default_rng(3)
        conf = rng.random(20000)
        right = rng.random(20000) < conf
        self.assertLess(calibration.ece(conf, right), 0.02)
        # a constant over-confident score is off by the gap
        self.assertAlmostEqual(calibration.ece([0.9] * 10, [1] * 5 + [0] * 5), 0.4)

    def test_share_right_above_and_nobody(self):
        self.assertEqual(calibration.share_right_above([0.85, 0.9, 0.3], [1, 0, 1]), (0.5, 2))
        self.assertEqual(calibration.share_right_above([0.1], [1]), (None, 0))
        self.assertAlmostEqual(calibration.nobody_ok([None, 0.05, 0.2, None]), 0.75)
        self.assertIsNone(calibration.nobody_ok([]))


class Outputs(unittest.TestCase):
    def test_scores_table_and_diagram(self):
        s = calibration.scores([(0.9, True), (0.2, False), (0.85, True), (0.4, True)])
        self.assertEqual((s['boxes'], s['right'], s['boxes_at_0.8'], s['right_at_0.8']), (4, 3, 2, 1.0))
        self.assertEqual(s['auroc'], 1.0)
        s['nobody_ok'] = 0.97
        md = calibration.table([('default', 'clean', s)])
        self.assertIn('| default | clean | 4 | 75% | 1.000 |', md)
        self.assertIn('100% of 2', md)
        with tempfile.TemporaryDirectory() as d:
            path = calibration.reliability_diagram(os.path.join(d, 'r.png'), [('a', s), ('b', s)])
            img = cv2.imread(path)
            self.assertIsNotNone(img)
            self.assertEqual(img.shape[2], 3)


class NonPerson(unittest.TestCase):
    def test_frames_have_no_torso_and_something_white(self):
        for kind in nonperson.KINDS:
            got = list(nonperson.frames(kind, 1, 5))
            self.assertEqual(len(got), 5)
            for i, img, truth in got:
                self.assertFalse(truth['torso_present'])
                self.assertEqual(truth['torso_box'], [0, 0, 0, 0])
                self.assertEqual(img.shape, (240, 320))
            white = sum(int((img > 0).sum()) for _, img, _ in got)
            self.assertEqual(white == 0, kind == 'empty', kind)

    def test_seeded(self):
        a = [img for _, img, _ in nonperson.frames('mixed', 4, 3)]
        b = [img for _, img, _ in nonperson.frames('mixed', 4, 3)]
        self.assertTrue(all((x == y).all() for x, y in zip(a, b)))


if __name__ == '__main__':
    unittest.main()
