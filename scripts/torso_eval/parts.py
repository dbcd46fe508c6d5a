"""Body-part scores of the tracker's segments against the per-pixel part ground truth.

Per frame, the segments of track_bag's /torso (TorsoStamped.segments: polygon and label) are filled into
a segment-index image (same 1/16-pixel fillPoly as the generator; a pixel inside several polygons
belongs to the first of them in the message). Figure pixels (true part 1..7 of /parts_ground_truth, so
white pixels of the silhouette that are no noise) outside every polygon go to the nearest segment when
one is at most NEAREST_PX away (outlines that cut a pixel's corner; distances by OpenCV's 5x5 chamfer
approximation of the Euclidean one), else they stay unsegmented. Only
figure pixels are scored; segment pixels on background or noise are ignored.

Classes: for purity the six parts torso (torso + pelvis), head (head + neck), arm_l, arm_r, leg_l,
leg_r; for labels and IoU the four torso, head, arm, leg (l and r together).

- purity: sum over segments of the pixels of its majority part / the segmented figure pixels (the
  area-weighted mean of the segments' purities), pooled over frames by pixels;
- label accuracy: figure pixels whose segment's label is their true class / all figure pixels
  (unlabelled, any other label and unsegmented pixels count as wrong);
- IoU per class: |union of the segments with that label  &  true class| / |... or ...|, both over figure
  pixels, pooled by pixels (sum of intersections / sum of unions);
- torso isolated: share of the frames with a true torso + pelvis where one segment has pixel IoU >=
  ISOLATED_IOU with it;
- torso segment (segments[torso_segment]): precision (share of its figure pixels that are torso or
  pelvis, pooled) and its IoU with the true torso + pelvis (mean over the frames with a torso, 0 when
  torso_segment is -1);
- best torso IoU: the mean over those frames of the highest pixel IoU of a segment with it;
- coverage: segmented figure pixels / figure pixels;
- confusion: figure pixels by true part (torso, pelvis, head, arm, leg) and given label (torso, head,
  arm, leg, unlabelled, unsegmented).

A frame is scored when it has figure pixels (figure present and not dropped); a frame the tracker wrote
no /torso for has every pixel unsegmented.
"""
import cv2
import numpy as np

NEAREST_PX = 2.5
ISOLATED_IOU = 0.6
LABELS = ('torso', 'head', 'arm', 'leg')
GIVEN = LABELS + ('unlabelled', 'unsegmented')
UNLABELLED, UNSEGMENTED = 4, 5
PURITY_PARTS = ('torso', 'head', 'arm_l', 'arm_r', 'leg_l', 'leg_r')
TRUE_ROWS = ('torso', 'pelvis', 'head', 'arm', 'leg')
# Part label value (body.PART_VALUES: 0 bg, 1 torso, 2 pelvis, 3 head, 4 arm_l, 5 arm_r, 6 leg_l,
# 7 leg_r, 8 noise) to the purity part, the label class and the confusion row; -1 = not a figure pixel.
TO_PURITY = np.array([-1, 0, 0, 1, 2, 3, 4, 5, -1])
TO_CLASS = np.array([-1, 0, 0, 1, 2, 2, 3, 3, -1])
TO_ROW = np.array([-1, 0, 1, 2, 3, 3, 4, 4, -1])


def label_index(label):
    """Index in GIVEN of a segment label: torso/head/arm/leg, else unlabelled."""
    try:
        return LABELS.index(label)
    except ValueError:
        return UNLABELLED


def segment_image(polygons, shape):
    """int32 image: index of the segment whose polygon covers the pixel (the first one when several
    do), -1 elsewhere. polygons: [[(x, y), ...], ...] in pixels."""
    seg = np.full(shape, -1, np.int32)
    for k in range(len(polygons) - 1, -1, -1):
        pts = np.asarray(polygons[k], dtype=np.float64)
        if len(pts) < 3:
            continue
        mask = np.zeros(shape, np.uint8)
        cv2.fillPoly(mask, [np.round(pts * 16).astype(np.int32).reshape(-1, 1, 2)], 1, cv2.LINE_8, 4)
        seg[mask > 0] = k
    return seg


def assign_nearest(seg, figure, max_dist=NEAREST_PX):
    """Figure pixels outside every segment take the index of the nearest segment pixel when that is
    at most max_dist away (5x5 chamfer distance, close to the Euclidean); returns a new image."""
    gaps = figure & (seg < 0)
    if not gaps.any() or not (seg >= 0).any():
        return seg
    # distanceTransformWithLabels: for every non-zero pixel the distance to, and the label of, the
    # nearest zero pixel (here: a segment pixel, each its own label).
    dist, nearest = cv2.distanceTransformWithLabels((seg < 0).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_5,
                                                   labelType=cv2.DIST_LABEL_PIXEL)
    owner = np.zeros(int(nearest.max()) + 1, np.int32)
    owner[nearest[seg >= 0]] = seg[seg >= 0]
    take = gaps & (dist <= max_dist)
    out = seg.copy()
    out[take] = owner[nearest[take]]
    return out


def frame_counts(parts, segments, torso_segment=-1):
    """Pixel counts of one frame (a dict of ints and small lists, so frames pool by adding them), or
    None when the frame has no figure pixel.

    parts: the part label image; segments: [(label, [(x, y), ...])] in message order, or None when the
    tracker wrote nothing for the frame; torso_segment: index into segments or -1."""
    parts = np.asarray(parts)
    figure = (parts >= 1) & (parts <= 7)
    n = int(figure.sum())
    if n == 0:
        return None
    segments = segments or []
    seg = assign_nearest(segment_image([pts for _, pts in segments], parts.shape), figure)
    s = seg[figure]
    v = parts[figure].astype(np.int64)
    given_of = np.array([label_index(lab) for lab, _ in segments] + [UNSEGMENTED], np.int64)
    given = given_of[s]                      # s == -1 picks the last entry: unsegmented
    cls, pur = TO_CLASS[v], TO_PURITY[v]
    k = len(segments)
    segmented = s >= 0
    per_seg = np.bincount(s[segmented] * 6 + pur[segmented], minlength=6 * k).reshape(k, 6) if k else np.zeros((0, 6))
    torso_true = cls == 0
    t_total = int(torso_true.sum())
    # pixel IoU of each segment with the true torso + pelvis
    seg_area = per_seg.sum(1)
    seg_torso = per_seg[:, 0]
    ious = seg_torso / np.maximum(1, seg_area + t_total - seg_torso) if k else np.zeros(0)
    conf = np.bincount(TO_ROW[v] * len(GIVEN) + given, minlength=len(TRUE_ROWS) * len(GIVEN))
    out = {
        'frames': 1, 'figure': n, 'segmented': int(segmented.sum()),
        'majority': int(per_seg.max(1).sum()) if k else 0,
        'label_correct': int((given == cls).sum()),
        'inter': [int(((given == c) & (cls == c)).sum()) for c in range(4)],
        'pred': [int((given == c).sum()) for c in range(4)],
        'true': [int((cls == c).sum()) for c in range(4)],
        'torso_frames': int(t_total > 0),
        'isolated': int(t_total > 0 and k > 0 and ious.max() >= ISOLATED_IOU),
        'best_torso_iou_sum': float(ious.max()) if t_total > 0 and k else 0.0,
        'torso_seg_area': 0, 'torso_seg_torso': 0, 'torso_seg_iou_sum': 0.0,
        'confusion': conf.reshape(len(TRUE_ROWS), len(GIVEN)).tolist(),
    }
    if 0 <= torso_segment < k:
        out['torso_seg_area'] = int(seg_area[torso_segment])
        out['torso_seg_torso'] = int(seg_torso[torso_segment])
        out['torso_seg_iou_sum'] = float(ious[torso_segment]) if t_total > 0 else 0.0
    return out


def pool(counts):
    """Sum of frame_counts() dicts or of earlier pools (None entries skipped); {} when there is none."""
    total = {}
    for c in counts:
        if c is None:
            continue
        for key, v in c.items():
            if key not in total:
                total[key] = v
            elif isinstance(v, list):
                total[key] = (np.array(total[key]) + np.array(v)).tolist()
            else:
                total[key] += v
    return total


def _ratio(a, b):
    return a / float(b) if b else None


def scores(total):
    """The scores of pooled counts (see the module text); {} for no scored frame."""
    if not total:
        return {}
    inter, pred, true = total['inter'], total['pred'], total['true']
    conf = np.array(total['confusion'], float)
    rows = conf.sum(1, keepdims=True)
    return {
        'frames': total['frames'],
        'figure_pixels': total['figure'],
        'purity': _ratio(total['majority'], total['segmented']),
        'label_accuracy': _ratio(total['label_correct'], total['figure']),
        'coverage': _ratio(total['segmented'], total['figure']),
        'iou': {c: _ratio(inter[i], pred[i] + true[i] - inter[i]) for i, c in enumerate(LABELS)},
        'torso_frames': total['torso_frames'],
        'torso_isolated': _ratio(total['isolated'], total['torso_frames']),
        'torso_segment_precision': _ratio(total['torso_seg_torso'], total['torso_seg_area']),
        'torso_segment_iou': _ratio(total['torso_seg_iou_sum'], total['torso_frames']),
        'best_torso_iou': _ratio(total['best_torso_iou_sum'], total['torso_frames']),
        'confusion': {'rows': list(TRUE_ROWS), 'columns': list(GIVEN), 'pixels': total['confusion'],
                      'row_shares': np.where(rows > 0, conf / np.maximum(rows, 1), 0).round(4).tolist()},
    }


def message_segments(msg):
    """[(label, [(x, y), ...])] and torso_segment of a TorsoStamped, or (None, -1) for None."""
    if msg is None:
        return None, -1
    return [(s.label, [(p.x, p.y) for p in s.polygon.points]) for s in msg.segments], msg.torso_segment
