"""Part scores (torso_eval.parts) on toy frames worked out by hand."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts'))
from torso_eval import parts  # noqa: E402

import numpy as np  # noqa: E402


def toy():
    """10 x 10 part image (values of body.PART_VALUES):
    row 0 background; rows 1-2 head; rows 3-6: torso in columns 0-5, arm_l in 6-9; rows 7-8: pelvis
    in 0-5, noise in 6-9; row 9 leg_r. Figure pixels: head 20, torso 24, arm 16, pelvis 12, leg 10 = 82."""
    img = np.zeros((10, 10), np.uint8)
    img[1:3, :] = 3
    img[3:7, :6], img[3:7, 6:] = 1, 4
    img[7:9, :6], img[7:9, 6:] = 2, 8
    img[9, :] = 7
    return img


A = [(0, 1), (5, 1), (5, 8), (0, 8)]       # columns 0-5, rows 1-8 (fillPoly includes the outline)
B = [(6, 1), (9, 1), (9, 8), (6, 8)]       # columns 6-9, rows 1-8


class Rasterising(unittest.TestCase):
    def test_rectangles_and_first_wins(self):
        seg = parts.segment_image([A, B], (10, 10))
        want = np.full((10, 10), -1)
        want[1:9, :6], want[1:9, 6:] = 0, 1
        self.assertTrue(np.array_equal(seg, want))
        # overlapping polygons: the pixel goes to the first segment in the message
        seg = parts.segment_image([B, [(0, 1), (6, 1), (6, 8), (0, 8)]], (10, 10))
        self.assertTrue((seg[1:9, 6] == 0).all())

    def test_nearest_within_reach(self):
        seg = parts.segment_image([A], (10, 10))
        figure = np.ones((10, 10), bool)
        out = parts.assign_nearest(seg, figure)
        # columns 6 and 7 are 1 and 2 px from column 5; 8 (3 px) and 9 are too far; row 9 is 1 px
        # below row 8, its column 7 about 2.2 px from (5, 8), its column 8 more than 3
        self.assertTrue((out[1:10, :8] == 0).all())
        self.assertTrue((out[:, 8:] == -1).all())
        self.assertTrue((out[0, :] == [0] * 8 + [-1, -1]).all())


class ToyFrames(unittest.TestCase):
    def test_two_segments(self):
        c = parts.frame_counts(toy(), [('torso', A), ('head', B)], torso_segment=0)
        s = parts.scores(c)
        # Row 9 goes to the segment above it. A: head 12, torso 24, pelvis 12, leg 6 -> 54 pixels, of
        # which 36 torso + pelvis (its majority part). B (noise not counted): head 8, arm 16, leg 4 -> 28,
        # majority arm 16.
        self.assertEqual((s['figure_pixels'], c['segmented'], c['majority']), (82, 82, 52))
        self.assertAlmostEqual(s['purity'], 52 / 82)
        # A is labelled torso: its 36 torso + pelvis pixels are right; B is labelled head: its 8 head.
        self.assertAlmostEqual(s['label_accuracy'], 44 / 82)
        self.assertAlmostEqual(s['coverage'], 1.0)
        # IoU: torso 36 / 54; head 8 / (28 + 20 - 8); nothing labelled arm or leg.
        self.assertEqual(s['iou'], {'torso': 36 / 54, 'head': 8 / 40, 'arm': 0.0, 'leg': 0.0})
        # A against the true torso + pelvis: 36 / (54 + 36 - 36) = 0.667 >= 0.6: isolated.
        self.assertEqual((s['torso_frames'], s['torso_isolated']), (1, 1.0))
        self.assertAlmostEqual(s['best_torso_iou'], 2 / 3)
        self.assertAlmostEqual(s['torso_segment_precision'], 36 / 54)
        self.assertAlmostEqual(s['torso_segment_iou'], 2 / 3)
        self.assertEqual(s['confusion']['columns'], ['torso', 'head', 'arm', 'leg', 'unlabelled', 'unsegmented'])
        self.assertEqual(s['confusion']['rows'], ['torso', 'pelvis', 'head', 'arm', 'leg'])
        self.assertEqual(s['confusion']['pixels'], [[24, 0, 0, 0, 0, 0], [12, 0, 0, 0, 0, 0], [12, 8, 0, 0, 0, 0],
                                                    [0, 16, 0, 0, 0, 0], [6, 4, 0, 0, 0, 0]])
        self.assertEqual(s['confusion']['row_shares'][2], [0.6, 0.4, 0, 0, 0, 0])

    def test_one_unlabelled_segment_and_unsegmented_pixels(self):
        c = parts.frame_counts(toy(), [('', A)], torso_segment=-1)
        s = parts.scores(c)
        # Columns 8-9 are more than 2.5 px from A: head 4, arm 8, leg 2 = 14 unsegmented pixels. A holds
        # the other 68: torso 24 + pelvis 12 = 36 (majority), head 16, arm 8, leg 8.
        self.assertEqual((c['segmented'], c['majority']), (68, 36))
        self.assertAlmostEqual(s['purity'], 36 / 68)
        self.assertAlmostEqual(s['coverage'], 68 / 82)
        self.assertEqual(s['label_accuracy'], 0.0)                  # unlabelled is wrong
        self.assertEqual(s['iou'], {'torso': 0.0, 'head': 0.0, 'arm': 0.0, 'leg': 0.0})
        self.assertEqual(s['torso_isolated'], 0.0)                  # 36 / 68 = 0.53 < 0.6
        self.assertAlmostEqual(s['best_torso_iou'], 36 / 68)
        self.assertIsNone(s['torso_segment_precision'])             # no torso segment
        self.assertEqual(s['torso_segment_iou'], 0.0)
        self.assertEqual(s['confusion']['pixels'], [[0, 0, 0, 0, 24, 0], [0, 0, 0, 0, 12, 0], [0, 0, 0, 0, 16, 4],
                                                    [0, 0, 0, 0, 8, 8], [0, 0, 0, 0, 8, 2]])

    def test_labels_l_and_r_together_but_not_for_purity(self):
        img = np.zeros((4, 4), np.uint8)
        img[:, :2], img[:, 2:] = 4, 5                  # arm_l left, arm_r right: 8 + 8
        c = parts.frame_counts(img, [('arm', [(0, 0), (3, 0), (3, 3), (0, 3)])])
        s = parts.scores(c)
        self.assertEqual(s['label_accuracy'], 1.0)
        self.assertEqual(s['iou']['arm'], 1.0)
        self.assertEqual(s['purity'], 0.5)             # one segment over two arms
        self.assertEqual(s['torso_frames'], 0)         # no torso: not a frame for "isolated"
        self.assertIsNone(s['torso_isolated'])

    def test_pooling_by_pixels(self):
        one = parts.frame_counts(toy(), [('torso', A), ('head', B)], torso_segment=0)
        two = parts.frame_counts(toy(), [('', A)])
        self.assertIsNone(parts.frame_counts(np.zeros((10, 10), np.uint8), [('torso', A)]))   # no figure
        self.assertIsNone(parts.frame_counts(np.full((10, 10), 8, np.uint8), []))             # noise only
        missed = parts.frame_counts(toy(), None)          # the tracker wrote nothing for the frame
        s = parts.scores(parts.pool([one, None, two, missed]))
        self.assertEqual((s['frames'], s['figure_pixels'], s['torso_frames']), (3, 3 * 82, 3))
        self.assertAlmostEqual(s['purity'], (52 + 36) / (82 + 68))
        self.assertAlmostEqual(s['label_accuracy'], 44 / (3 * 82))
        self.assertAlmostEqual(s['coverage'], (82 + 68) / (3 * 82))
        self.assertAlmostEqual(s['iou']['torso'], 36 / (54 + 3 * 36 - 36))
        self.assertAlmostEqual(s['torso_isolated'], 1 / 3)
        self.assertAlmostEqual(s['torso_segment_iou'], (2 / 3) / 3)
        self.assertAlmostEqual(s['torso_segment_precision'], 36 / 54)
        self.assertAlmostEqual(s['best_torso_iou'], (2 / 3 + 36 / 68) / 3)
        self.assertEqual(s['confusion']['pixels'][4], [6, 4, 0, 0, 8, 2 + 10])
        # pooling pools
        self.assertEqual(parts.pool([parts.pool([one, two]), missed]), parts.pool([one, two, missed]))
        self.assertEqual(parts.scores({}), {})


if __name__ == '__main__':
    unittest.main()
