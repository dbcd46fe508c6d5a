"""Is the confidence a probability? (issue 14) AUROC, Brier score, expected calibration error and a
reliability diagram of confidences against outcomes (the box has IoU >= 0.5 with the true torso).

An item is (confidence, right): right is True when the reported box has IoU >= SUCCESS_IOU with the true
torso (a box on a frame without a torso is wrong). Frames without a box are not items: "no box" is no
claim (they are counted apart as 'no_box')."""
import math

import cv2
import numpy as np

BINS = 10


def auroc(conf, right):
    """Area under the ROC curve of conf as a score for right (ties count half; Mann-Whitney U).
    None when one of the classes is empty."""
    conf = np.asarray(conf, float)
    right = np.asarray(right, bool)
    npos, nneg = int(right.sum()), int((~right).sum())
    if npos == 0 or nneg == 0:
        return None
    order = np.argsort(conf, kind='mergesort')
    c = conf[order]
    ranks = np.empty(len(c))
    i = 0
    while i < len(c):                      # average ranks of ties (1-based)
        j = i
        while j + 1 < len(c) and c[j + 1] == c[i]:
            j += 1
        ranks[i:j + 1] = (i + j) / 2.0 + 1.0
        i = j + 1
    r = np.empty(len(c))
    r[order] = ranks
    return float((r[right].sum() - npos * (npos + 1) / 2.0) / (npos * nneg))


def brier(conf, right):
    """Mean squared difference of confidence and outcome (0 best); None without items."""
    if len(conf) == 0:
        return None
    conf = np.asarray(conf, float)
    return float(np.mean((conf - np.asarray(right, float)) ** 2))


def bins(conf, right, n=BINS):
    """Per equal-width bin of [0, 1] (the last one closed): (count, mean confidence, share right);
    the means are None for an empty bin."""
    conf = np.clip(np.asarray(conf, float), 0.0, 1.0)
    right = np.asarray(right, float)
    idx = np.minimum((conf * n).astype(int), n - 1)
    out = []
    for b in range(n):
        sel = idx == b
        k = int(sel.sum())
        out.append((k, float(conf[sel].mean()) if k else None, float(right[sel].mean()) if k else None))
    return out


def ece(conf, right, n=BINS):
    """Expected calibration error: sum over the n bins of (bin share) * |mean confidence - share right|."""
    if len(conf) == 0:
        return None
    total = float(len(conf))
    return float(sum(k / total * abs(c - r) for k, c, r in bins(conf, right, n) if k))


def share_right_above(conf, right, threshold=0.8):
    """(share right, count) of the items with confidence >= threshold; (None, 0) when there is none."""
    conf = np.asarray(conf, float)
    sel = conf >= threshold
    k = int(sel.sum())
    return (float(np.asarray(right, float)[sel].mean()) if k else None), k


def scores(items, no_box=0):
    """items: [(confidence, right)]. All the numbers of one row of the table."""
    conf = [c for c, _ in items]
    right = [bool(r) for _, r in items]
    hi, n_hi = share_right_above(conf, right)
    return {'boxes': len(items), 'no_box': no_box, 'right': int(sum(right)),
            'auroc': auroc(conf, right), 'brier': brier(conf, right), 'ece': ece(conf, right),
            'right_at_0.8': hi, 'boxes_at_0.8': n_hi,
            'mean_confidence': float(np.mean(conf)) if conf else None,
            'bins': bins(conf, right)}


def nobody_ok(confidences_or_none):
    """Share of the no-torso frames with no box (None) or a confidence below 0.1; None without frames."""
    v = list(confidences_or_none)
    if not v:
        return None
    return sum(1 for c in v if c is None or c < 0.1) / float(len(v))


def reliability_diagram(path, curves, title='reliability'):
    """curves: [(label, scores dict)] drawn as share right against mean confidence per bin (dot area ~
    items), with the diagonal and a count histogram below. Written with cv2 (no matplotlib)."""
    colours = [(40, 40, 220), (200, 120, 30), (40, 160, 40), (160, 40, 160), (0, 140, 255), (120, 120, 120)]
    W, m = 560, 50
    side = W - 2 * m
    hist_h = 70
    H = m + side + 40 + hist_h + 18 + 14 * len(curves) + 10
    img = np.full((H, W, 3), 255, np.uint8)
    x0, y0 = m, m + side              # origin of the diagram (bottom left)

    def pt(c, r):
        return int(round(x0 + c * side)), int(round(y0 - r * side))
    cv2.rectangle(img, (x0, m), (x0 + side, y0), (0, 0, 0), 1)
    for k in range(1, 10):
        cv2.line(img, pt(k / 10.0, 0), pt(k / 10.0, 1), (230, 230, 230), 1)
        cv2.line(img, pt(0, k / 10.0), pt(1, k / 10.0), (230, 230, 230), 1)
    cv2.line(img, pt(0, 0), pt(1, 1), (150, 150, 150), 1, cv2.LINE_AA)
    for k in range(0, 11, 2):
        cv2.putText(img, '%.1f' % (k / 10.0), (pt(k / 10.0, 0)[0] - 10, y0 + 16), cv2.FONT_HERSHEY_SIMPLEX, 0.38,
                    (0, 0, 0), 1, cv2.LINE_AA)
        cv2.putText(img, '%.1f' % (k / 10.0), (8, pt(0, k / 10.0)[1] + 4), cv2.FONT_HERSHEY_SIMPLEX, 0.38,
                    (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, title[:80], (m // 2, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, 'confidence', (x0 + side // 2 - 35, y0 + 32), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (0, 0, 0), 1,
                cv2.LINE_AA)
    cv2.putText(img, 'share right', (x0 + 4, m + 14), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (0, 0, 0), 1, cv2.LINE_AA)
    hist_top = y0 + 40
    cv2.putText(img, 'boxes per bin', (x0 + 4, hist_top + 10), cv2.FONT_HERSHEY_SIMPLEX, 0.36, (0, 0, 0), 1,
                cv2.LINE_AA)
    for ci, (label, s) in enumerate(curves):
        col = colours[ci % len(colours)]
        pts = [(pt(c, r), k) for k, c, r in s['bins'] if k]
        total = max(1, sum(k for k, _, _ in s['bins']))
        for (p, _), (q, _) in zip(pts, pts[1:]):
            cv2.line(img, p, q, col, 2, cv2.LINE_AA)
        for p, k in pts:
            cv2.circle(img, p, max(2, int(round(2 + 8 * math.sqrt(k / total)))), col, -1, cv2.LINE_AA)
        txt = '%s: AUROC %s  Brier %s  ECE %s  (n=%d)' % (
            label, _f(s['auroc']), _f(s['brier']), _f(s['ece']), s['boxes'])
        cv2.putText(img, txt, (m // 2, hist_top + hist_h + 18 + 14 * ci), cv2.FONT_HERSHEY_SIMPLEX, 0.38, col, 1,
                    cv2.LINE_AA)
        # histogram: share of the items per bin, one thin bar per curve
        bw = side / 10.0 / (len(curves) + 1)
        for b, (k, _, _) in enumerate(s['bins']):
            h = int(round(hist_h * k / total))
            xa = int(x0 + b * side / 10.0 + (ci + 0.5) * bw)
            cv2.rectangle(img, (xa, hist_top + hist_h - h), (int(xa + bw) - 1, hist_top + hist_h), col, -1)
    cv2.line(img, (x0, hist_top + hist_h), (x0 + side, hist_top + hist_h), (0, 0, 0), 1)
    cv2.imwrite(path, img)
    return path


def _f(v, digits=3):
    return '–' if v is None else ('%.*f' % (digits, v))


def table(rows):
    """rows: [(variant, set, scores)] -> markdown."""
    out = ['| variant | set | boxes | right | AUROC | Brier | ECE (10 bins) | right at confidence ≥ 0.8 | '
           'no torso: no box or < 0.1 |',
           '|---|---|---:|---:|---:|---:|---:|---|---:|']
    for variant, set_name, s in rows:
        hi = ('%s of %d' % (_pct(s['right_at_0.8']), s['boxes_at_0.8'])) if s['boxes_at_0.8'] else '–'
        out.append('| %s | %s | %d | %s | %s | %s | %s | %s | %s |' % (
            variant, set_name, s['boxes'], _pct(s['right'] / s['boxes'] if s['boxes'] else None), _f(s['auroc']),
            _f(s['brier']), _f(s['ece']), hi, _pct(s.get('nobody_ok'))))
    return '\n'.join(out)


def _pct(v):
    return '–' if v is None else '%.0f%%' % (100 * v)


# ---- scripts/evaluate's section ---------------------------------------------------------------------

def frame_item(truth_box, visible_fraction, pred_box, confidence, success_iou=0.5):
    """One frame of one method for the calibration pools: [confidence or None (no box), right, class]."""
    from . import metrics
    cls = metrics.frame_class(truth_box, visible_fraction)
    if metrics.is_empty(pred_box):
        return [None, False, cls]
    return [float(confidence), metrics.iou(pred_box, truth_box) >= success_iou, cls]


def pooled_scores(items):
    """Scores over frame items: boxes only; nobody_ok over the frames without a torso."""
    boxes = [(c, r) for c, r, _ in items if c is not None]
    s = scores(boxes, no_box=sum(1 for c, _, _ in items if c is None))
    s['nobody_ok'] = nobody_ok(c for c, _, cls in items if cls == 'absent')
    s['visible_auroc'] = auroc([c if c is not None else 0.0 for c, _, cls in items if cls == 'visible'],
                               [r for _, r, cls in items if cls == 'visible'])
    return s


NOTES = ('Calibration of `confidence` as the probability that the published box has IoU ≥ 0.5 with the true '
         'torso, over the frames with a box (a box on a frame without a torso is wrong); right = share of those '
         'boxes with IoU ≥ 0.5. ECE: 10 equal-width bins, weighted by their share of the boxes. "No torso": '
         'frames without a true torso (figure gone, dropped frames) with no box or a confidence below 0.1. The '
         'default variant publishes the calibrated probability (config/confidence_model.yaml, '
         '`scripts/fit_confidence`), the thesis variant the thesis\'s area confidence (eq. 3.5/3.6).')


def section(results, variant_labels, plot_path):
    """(markdown lines, summary dict) of the calibration of every variant, clean and corrupted, pooled
    over the single-person results (each with result['calibration'] = {variant key: [frame items]})."""
    pools = {}
    for r in results:
        set_name = 'corrupted' if r['corrupted'] else 'clean'
        for key, items in r.get('calibration', {}).items():
            for s in (set_name, 'all'):
                pools.setdefault((key, s), []).extend(items)
    if not pools:
        return [], {}
    rows, summary, curves = [], {}, []
    for key in variant_labels:
        for set_name in ('clean', 'corrupted', 'all'):
            if (key, set_name) not in pools:
                continue
            s = pooled_scores(pools[(key, set_name)])
            rows.append((variant_labels[key], set_name, s))
            summary.setdefault(key, {})[set_name] = s
            if set_name != 'all':
                curves.append(('%s %s' % (variant_labels[key], set_name), s))
    reliability_diagram(plot_path, curves, 'share of boxes with IoU >= 0.5 per confidence bin')
    md = ['### Confidence: is it the probability that the box is right? (issue 14)', '', table(rows), '', NOTES, '']
    return md, summary
