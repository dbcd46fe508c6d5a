"""Scoring of torso boxes against ground truth: one figure per frame, and several people (CLEAR-MOT).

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


EDGES = ('left', 'right', 'top', 'bottom')


def edge_errors(pred, true):
    """Signed offsets of the predicted box's edges from the true box's, both as (x, y, w, h) in pixel-extent
    coordinates (a box covers [x, x + w) x [y, y + h), as iou() reads it): left, right, top, bottom in px,
    positive = the edge lies right of / below the true one; None when either box is empty."""
    if is_empty(pred) or is_empty(true):
        return None
    return {'left': pred[0] - true[0], 'right': (pred[0] + pred[2]) - (true[0] + true[2]),
            'top': pred[1] - true[1], 'bottom': (pred[1] + pred[3]) - (true[1] + true[3])}


def edge_bias(pairs):
    """Mean signed edge offsets of (pred, true) box pairs (empty ones skipped): per edge in px and as a fraction
    of the true box's width (left, right) or height (top, bottom), and the width / height / centre errors.
    {'n': 0} when no pair has two boxes."""
    rows = [(edge_errors(p, t), t) for p, t in pairs]
    rows = [(e, t) for e, t in rows if e is not None]
    out = {'n': len(rows)}
    if not rows:
        return out
    for edge in EDGES:
        size = 2 if edge in ('left', 'right') else 3
        out[edge] = sum(e[edge] for e, _ in rows) / len(rows)
        out[edge + '_frac'] = sum(e[edge] / float(t[size]) for e, t in rows) / len(rows)
    out['width'] = out['right'] - out['left']
    out['height'] = out['bottom'] - out['top']
    out['centre_x'] = 0.5 * (out['left'] + out['right'])
    out['centre_y'] = 0.5 * (out['top'] + out['bottom'])
    return out


def edge_bias_line(bias):
    """One line of edge_bias(): 'left -2.5 px (-0.12 w), right ...'."""
    if not bias.get('n'):
        return 'edges: no pairs'
    return ('edges (%d boxes, box - truth, + = right/down): left %+.2f px (%+.3f w), right %+.2f px (%+.3f w), '
            'top %+.2f px (%+.3f h), bottom %+.2f px (%+.3f h); width %+.2f, height %+.2f, centre x %+.2f, y %+.2f px'
            % (bias['n'], bias['left'], bias['left_frac'], bias['right'], bias['right_frac'], bias['top'],
               bias['top_frac'], bias['bottom'], bias['bottom_frac'], bias['width'], bias['height'],
               bias['centre_x'], bias['centre_y']))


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


# Several people (CLEAR-MOT, Bernardin & Stiefelhagen 2008), on torso boxes.
MATCH_IOU = 0.3


def match_frame(truths, preds, last):
    """Correspondence of one frame: {person id: index into preds}.

    truths: {person id: torso box} of the persons whose torso is in the image; preds: [(track id, box,
    confidence)] with non-empty boxes; last: {person id: track id} matched in the previous frame. A
    correspondence of the previous frame is kept while its IoU is still >= MATCH_IOU (so a track that
    stays on its person is not switched for a slightly better box); the rest are paired greedily by
    highest IoU, down to MATCH_IOU."""
    match, used = {}, set()
    index = {}
    for k, (track, _, _) in enumerate(preds):
        index.setdefault(track, k)
    for person, track in sorted(last.items()):
        k = index.get(track)
        if person in truths and k is not None and iou(preds[k][1], truths[person]) >= MATCH_IOU:
            match[person] = k
            used.add(k)
    pairs = sorted(((iou(preds[k][1], box), person, k) for person, box in truths.items() if person not in match
                    for k in range(len(preds)) if k not in used), key=lambda c: (-c[0], c[1], c[2]))
    for value, person, k in pairs:
        if value < MATCH_IOU:
            break
        if person not in match and k not in used:
            match[person] = k
            used.add(k)
    return match


def multi_records(frames):
    """Per-frame records of one sequence, for multi_score().

    frames: iterable of (truths, preds, primary), truths [(person id, torso box, visible fraction)] of
    the persons in the image, preds [(track id, box, confidence)] as the tracker reported them (empty
    boxes are ignored), primary the index in preds of the figure /torso publishes (-1: none).

    A record holds 'pairs': (person, class as frame_class() gives it, IoU or 0 when unmatched) per
    person whose torso is in the image; 'misses': visible pairs unmatched; 'false_positives':
    unmatched predictions with confidence >= LOW_CONFIDENCE (a matched hidden person is no false
    positive, an unmatched one no miss); 'switched': the persons matched to another track id than at
    their previous match, however long ago (identity switches); 'primary_person': the person the
    primary prediction is matched to (None); 'primary_change': it differs from the last frame's
    primary person that was not None."""
    last_frame, last_track, last_primary, out = {}, {}, None, []
    for truths, preds, primary in frames:
        index = [k for k, p in enumerate(preds) if not is_empty(p[1])]
        live = [preds[k] for k in index]
        match = match_frame({person: box for person, box, _ in truths if not is_empty(box)}, live, last_frame)
        rec = {'pairs': [], 'misses': 0, 'false_positives': 0, 'switched': [], 'primary_change': False}
        for person, box, visible in truths:
            if is_empty(box):
                continue
            cls, k = frame_class(box, visible), match.get(person)
            rec['pairs'].append((person, cls, iou(live[k][1], box) if k is not None else 0.0))
            if k is None:
                rec['misses'] += cls == 'visible'
                continue
            if person in last_track and last_track[person] != live[k][0]:
                rec['switched'].append(person)
            last_track[person] = live[k][0]
        matched = set(match.values())
        rec['false_positives'] = sum(1 for k, p in enumerate(live) if k not in matched and p[2] >= LOW_CONFIDENCE)
        primary_person = {index[k]: person for person, k in match.items()}.get(primary)
        if primary_person is not None:
            rec['primary_change'] = last_primary is not None and primary_person != last_primary
            last_primary = primary_person
        rec['primary_person'] = primary_person
        last_frame = {person: live[k][0] for person, k in match.items()}
        out.append(rec)
    return out


def multi_score(records):
    """Scores of multi_records() of one sequence, or of several pooled (concatenated).

    mean_iou over the visible (person, frame) pairs, unmatched = 0; hidden_mean_iou the same over the
    hidden pairs; MOTA = 1 - (misses + false positives + switches) / visible pairs."""
    pairs = [p for r in records for p in r['pairs']]
    vis = [v for _, cls, v in pairs if cls == 'visible']
    hid = [v for _, cls, v in pairs if cls == 'hidden']
    misses = sum(r['misses'] for r in records)
    fps = sum(r['false_positives'] for r in records)
    switches = sum(len(r['switched']) for r in records)
    return {
        'frames': len(records), 'visible_pairs': len(vis), 'hidden_pairs': len(hid),
        'mean_iou': _mean(vis), 'success': _mean([v >= SUCCESS_IOU for v in vis]),
        'hidden_mean_iou': _mean(hid),
        'misses': misses, 'false_positives': fps, 'id_switches': switches,
        'mota': 1.0 - (misses + fps + switches) / len(vis) if vis else None,
        'primary_changes': sum(r['primary_change'] for r in records),
    }
