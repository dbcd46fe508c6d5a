"""Metrics against values worked out by hand."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts'))
from torso_eval import metrics  # noqa: E402
from torso_eval.baselines import Anthropometric, largest_component_box, polygon_box  # noqa: E402

import numpy as np  # noqa: E402


class EdgeBias(unittest.TestCase):
    def test_signed_edge_offsets_in_px_and_as_a_share_of_the_true_box(self):
        # Box 2 px left and 1 px right of a 20 x 40 truth: 3 px too wide, its centre 0.5 px left.
        e = metrics.edge_errors((8, 10, 23, 41), (10, 10, 20, 40))
        self.assertEqual(e, {'left': -2, 'right': 1, 'top': 0, 'bottom': 1})
        b = metrics.edge_bias([((8, 10, 23, 41), (10, 10, 20, 40)), ((12, 8, 20, 40), (10, 10, 20, 40)),
                               (None, (10, 10, 20, 40)), ((1, 1, 5, 5), (0, 0, 0, 0))])
        self.assertEqual(b['n'], 2)   # boxes missing on either side are skipped
        self.assertAlmostEqual(b['left'], 0.0)
        self.assertAlmostEqual(b['right'], 1.5)
        self.assertAlmostEqual(b['left_frac'], 0.0)
        self.assertAlmostEqual(b['right_frac'], 1.5 / 20)
        self.assertAlmostEqual(b['top'], -1.0)
        self.assertAlmostEqual(b['bottom_frac'], -0.5 / 40)
        self.assertAlmostEqual(b['width'], 1.5)
        self.assertAlmostEqual(b['centre_x'], 0.75)
        self.assertEqual(metrics.edge_bias([]), {'n': 0})
        self.assertIn('left +0.00 px', metrics.edge_bias_line(b))


class IoU(unittest.TestCase):
    def test_overlapping_boxes(self):
        # 10x10 boxes offset by (5, 5): overlap 5x5 = 25, union 100 + 100 - 25 = 175.
        self.assertAlmostEqual(metrics.iou((0, 0, 10, 10), (5, 5, 10, 10)), 25 / 175)

    def test_contained_box(self):
        # 4x4 inside 8x8: 16 / 64.
        self.assertAlmostEqual(metrics.iou((2, 2, 4, 4), (0, 0, 8, 8)), 0.25)

    def test_identical_disjoint_touching_empty(self):
        self.assertEqual(metrics.iou((3, 4, 5, 6), (3, 4, 5, 6)), 1.0)
        self.assertEqual(metrics.iou((0, 0, 5, 5), (20, 20, 5, 5)), 0.0)
        self.assertEqual(metrics.iou((0, 0, 5, 5), (5, 0, 5, 5)), 0.0)   # shares an edge only
        self.assertEqual(metrics.iou((0, 0, 0, 0), (0, 0, 5, 5)), 0.0)
        self.assertEqual(metrics.iou(None, (0, 0, 5, 5)), 0.0)

    def test_horizontal_shift(self):
        # 40x60 box shifted by 10: overlap 30x60, union 2*2400 - 1800 = 3000.
        self.assertAlmostEqual(metrics.iou((100, 50, 40, 60), (110, 50, 40, 60)), 0.6)


class CentreError(unittest.TestCase):
    def test_diagonal(self):
        # centres (5, 5) and (10, 10): distance sqrt(50), over the true height 10.
        self.assertAlmostEqual(metrics.centre_error((5, 5, 10, 10), (0, 0, 10, 10)), math.sqrt(50) / 10)

    def test_uses_true_height(self):
        # centres (12, 40) and (12, 25): 15 px, true height 30 -> 0.5.
        self.assertAlmostEqual(metrics.centre_error((2, 30, 20, 20), (2, 10, 20, 30)), 0.5)


class Score(unittest.TestCase):
    def test_sequence(self):
        truth = (0, 0, 10, 10)
        recs = [metrics.frame_record(truth, 1.0, (0, 0, 10, 10)),          # IoU 1
                metrics.frame_record(truth, 0.9, (5, 5, 10, 10)),          # IoU 25/175
                metrics.frame_record(truth, 0.8, None),                    # missed: IoU 0, no centre error
                metrics.frame_record(truth, 0.3, (0, 0, 10, 10)),          # hidden, IoU 1
                metrics.frame_record((0, 0, 0, 0), 0.0, None),             # absent, nothing reported: ok
                metrics.frame_record((0, 0, 0, 0), 0.0, (1, 1, 4, 4), 0.2),  # held box, low confidence: ok
                metrics.frame_record((0, 0, 0, 0), 0.0, (1, 1, 4, 4), 0.9)]  # confident false box: wrong
        s = metrics.score(recs)
        self.assertEqual((s['visible_frames'], s['hidden_frames'], s['absent_frames']), (3, 1, 3))
        self.assertAlmostEqual(s['mean_iou'], (1 + 25 / 175 + 0) / 3)
        self.assertAlmostEqual(s['success'], 1 / 3)
        self.assertAlmostEqual(s['centre_error'], (0 + math.sqrt(50) / 10) / 2)
        self.assertAlmostEqual(s['reported'], 2 / 3)
        self.assertAlmostEqual(s['absent_ok'], 2 / 3)
        self.assertEqual(s['hidden_mean_iou'], 1.0)

    def test_visibility_threshold(self):
        self.assertEqual(metrics.frame_class((0, 0, 5, 5), 0.5), 'visible')
        self.assertEqual(metrics.frame_class((0, 0, 5, 5), 0.49), 'hidden')
        self.assertEqual(metrics.frame_class((0, 0, 0, 0), 1.0), 'absent')

    def test_empty(self):
        s = metrics.score([])
        self.assertIsNone(s['mean_iou'])
        self.assertIsNone(s['absent_ok'])


class Baselines(unittest.TestCase):
    def test_polygon_box(self):
        self.assertEqual(polygon_box([(2.0, 3.0), (7.5, 3.0), (7.5, 9.9), (2.0, 9.9)]), (2, 3, 6, 7))
        self.assertIsNone(polygon_box([]))

    def test_largest_component(self):
        img = np.zeros((100, 100), np.uint8)
        img[10:20, 10:20] = 255        # 100 px
        img[40:80, 50:70] = 255        # 800 px: the figure
        self.assertEqual(largest_component_box(img), (50, 40, 20, 40))
        self.assertIsNone(largest_component_box(np.zeros((100, 100), np.uint8)))

    def test_anthropometric_fractions(self):
        img = np.zeros((240, 320), np.uint8)
        img[20:220, 100:200] = 255     # figure box 100 wide, 200 high
        box = Anthropometric((0.25, 0.5, 0.2, 0.8))(img)
        # rows 20 + 50 .. 20 + 100, columns 100 + 20 .. 100 + 80
        self.assertEqual(box, (120, 70, 60, 50))


class SeveralPeople(unittest.TestCase):
    """Two persons A (id 1) and B (id 2) standing still, 4 frames; C (id 3) hidden in frames 0-1."""
    A, B, C = (0, 0, 10, 10), (50, 0, 10, 10), (100, 50, 10, 10)

    def frames(self):
        truth = [(1, self.A, 1.0), (2, self.B, 1.0)]
        fp = (9, (100, 100, 10, 10), 0.9)                # far from everybody, confident: a false positive
        return [
            # 0: 7 on A (IoU 1), 8 on B moved 2 px (IoU 80/120); 12 on hidden C; an empty box is ignored
            (truth + [(3, self.C, 0.2)],
             [(7, self.A, 1.0), (8, (52, 0, 10, 10), 1.0), (12, self.C, 1.0), (13, (0, 0, 0, 0), 0.9)], 0),
            # 1: B missed; one false positive; a low-confidence box is none; C hidden and not found: no miss
            (truth + [(3, self.C, 0.2)], [(7, self.A, 1.0), fp, (10, (200, 200, 5, 5), 0.1)], 0),
            # 2: the tracker swaps its ids: A now on 8, B on 7 -> two identity switches
            (truth, [(8, self.A, 1.0), (7, self.B, 1.0)], 1),
            # 3: 7 stays on B (IoU 70/130 >= 0.3), so the exact box of the new track 11 is a false
            # positive, not a third switch; no primary
            (truth, [(8, self.A, 1.0), (7, (53, 0, 10, 10), 1.0), (11, self.B, 0.9)], -1),
        ]

    def test_records(self):
        recs = metrics.multi_records(self.frames())
        self.assertEqual([r['misses'] for r in recs], [0, 1, 0, 0])
        self.assertEqual([r['false_positives'] for r in recs], [0, 1, 0, 1])
        self.assertEqual([r['switched'] for r in recs], [[], [], [1, 2], []])
        self.assertEqual([r['primary_person'] for r in recs], [1, 1, 2, None])
        self.assertEqual([r['primary_change'] for r in recs], [False, False, True, False])
        self.assertEqual(recs[0]['pairs'], [(1, 'visible', 1.0), (2, 'visible', 80 / 120), (3, 'hidden', 1.0)])
        self.assertEqual(recs[3]['pairs'][1], (2, 'visible', 70 / 130))

    def test_score(self):
        s = metrics.multi_score(metrics.multi_records(self.frames()))
        self.assertEqual((s['frames'], s['visible_pairs'], s['hidden_pairs']), (4, 8, 2))
        self.assertEqual((s['misses'], s['false_positives'], s['id_switches'], s['primary_changes']), (1, 2, 2, 1))
        # A: 1, 1, 1, 1; B: 80/120, missed, 1, 70/130
        self.assertAlmostEqual(s['mean_iou'], (4 + 80 / 120 + 0 + 1 + 70 / 130) / 8)
        self.assertAlmostEqual(s['success'], 7 / 8)
        self.assertAlmostEqual(s['hidden_mean_iou'], 0.5)
        self.assertAlmostEqual(s['mota'], 1 - (1 + 2 + 2) / 8)

    def test_pooling_adds_up(self):
        recs = metrics.multi_records(self.frames())
        s = metrics.multi_score(recs + recs)
        self.assertEqual((s['visible_pairs'], s['id_switches'], s['primary_changes']), (16, 4, 2))
        self.assertAlmostEqual(s['mota'], 1 - 10 / 16)

    def test_greedy_takes_the_best_pair_and_a_threshold(self):
        # Two boxes near A: the better one is matched, the other is a false positive. B's only
        # candidate overlaps it by 2/8 x 10 -> IoU 20/180 < 0.3: B missed, that box a false positive too.
        recs = metrics.multi_records([([(1, self.A, 1.0), (2, self.B, 1.0)],
                                       [(5, (1, 0, 10, 10), 1.0), (6, (0, 0, 10, 10), 1.0),
                                        (7, (58, 0, 10, 10), 1.0)], 0)])
        self.assertEqual(recs[0]['pairs'], [(1, 'visible', 1.0), (2, 'visible', 0.0)])
        self.assertEqual((recs[0]['misses'], recs[0]['false_positives'], recs[0]['primary_person']), (1, 2, None))

    def test_switch_counts_against_the_previous_match_however_old(self):
        # A on track 1, then unmatched for a frame, then on track 2: one switch.
        recs = metrics.multi_records([([(1, self.A, 1.0)], [(1, self.A, 1.0)], 0),
                                      ([(1, self.A, 1.0)], [], -1),
                                      ([(1, self.A, 1.0)], [(2, self.A, 1.0)], 0)])
        self.assertEqual([r['switched'] for r in recs], [[], [], [1]])
        self.assertEqual(metrics.multi_score(recs)['mota'], 1 - 2 / 3)

    def test_no_visible_pairs(self):
        self.assertIsNone(metrics.multi_score([])['mota'])


if __name__ == '__main__':
    unittest.main()
