"""Scoring of torso boxes against ground truth.

Boxes are (x, y, w, h) in pixels, w = h = 0 meaning "no torso". Each frame falls in one class:
  visible  - the torso is there and at least HIDDEN_BELOW of it is uncovered: the main scores;
  hidden   - the torso is there but mostly covered or outside the image: scored separately;
  absent   - no figure (or no torso) in the image: right when no box is reported or its confidence
             is below LOW_CONFIDENCE (a held box flagged as unreliable).
"""
import math

SUCCESS_IOU = 0.5
HIDDEN_BELOW = 0.5
LOW_CONFIDENCE = 0.3


def is_empty(box):
    return box is None or box[2] <= 0 or box[3] <= 0


def iou(a, b):
    """Intersection over union of two boxes; 0 when either is empty."""
    if is_empty(a) or is_empty(b):
        return 0.0
    ix = min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0])
    iy = min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1])
    if ix <= 0 or iy <= 0:
        return 0.0
    inter = ix * iy
    return inter / float(a[2] * a[3] + b[2] * b[3] - inter)


def centre_error(pred, true):
    """Distance between box centres over the true box's height."""
    dx = (pred[0] + pred[2] / 2.0) - (true[0] + true[2] / 2.0)
    dy = (pred[1] + pred[3] / 2.0) - (true[1] + true[3] / 2.0)
    return math.hypot(dx, dy) / float(true[3])


def frame_class(truth_box, visible_fraction):
    if is_empty(truth_box):
        return 'absent'
    return 'visible' if visible_fraction >= HIDDEN_BELOW else 'hidden'


def frame_record(truth_box, visible_fraction, pred_box, confidence=1.0):
    """Everything score() needs about one frame of one method."""
    cls = frame_class(truth_box, visible_fraction)
    rec = {'class': cls, 'iou': None, 'centre_error': None, 'absent_ok': None}
    if cls == 'absent':
        rec['absent_ok'] = is_empty(pred_box) or confidence < LOW_CONFIDENCE
    else:
        rec['iou'] = iou(pred_box, truth_box)
        if not is_empty(pred_box):
            rec['centre_error'] = centre_error(pred_box, truth_box)
    return rec


def _mean(values):
    return sum(values) / len(values) if values else None


def score(records):
    """Scores of a list of frame records (one sequence, or several pooled frame by frame).

    mean_iou and success count frames without a box as IoU 0; centre_error is the mean over the
    visible frames that have a box, reported is the fraction of visible frames that have one."""
    vis = [r for r in records if r['class'] == 'visible']
    hid = [r for r in records if r['class'] == 'hidden']
    absent = [r for r in records if r['class'] == 'absent']
    errors = [r['centre_error'] for r in vis if r['centre_error'] is not None]
    return {
        'frames': len(records), 'visible_frames': len(vis), 'hidden_frames': len(hid),
        'absent_frames': len(absent),
        'mean_iou': _mean([r['iou'] for r in vis]),
        'success': _mean([r['iou'] >= SUCCESS_IOU for r in vis]),
        'centre_error': _mean(errors),
        'reported': len(errors) / len(vis) if vis else None,
        'absent_ok': _mean([r['absent_ok'] for r in absent]),
        'hidden_mean_iou': _mean([r['iou'] for r in hid]),
        'hidden_success': _mean([r['iou'] >= SUCCESS_IOU for r in hid]),
    }
