"""Markdown tables, PNG plots (drawn with cv2, no matplotlib) and the README accuracy section."""
import os
import re

import cv2
import numpy as np

METHODS = (('tracker', 'torso_tracker'), ('largest_segment', 'largest segment'),
           ('anthropometric', 'anthropometric box'), ('csrt', 'CSRT'), ('kcf', 'KCF'))
COLOURS = {'tracker': (40, 40, 230), 'largest_segment': (0, 160, 255), 'anthropometric': (200, 120, 0),
           'csrt': (60, 170, 60), 'kcf': (170, 60, 170)}
BEGIN, END = '<!-- accuracy:begin -->', '<!-- accuracy:end -->'


def _f(v, pct=False):
    if v is None:
        return '–'
    return '%.0f%%' % (100 * v) if pct else '%.3f' % v


def aggregate_table(aggregates, methods):
    rows = ['| set | method | visible frames | mean IoU | IoU ≥ 0.5 | centre err / h | box reported | '
            'no-figure ok | hidden: mean IoU (frames) |', '|---|---|---:|---:|---:|---:|---:|---:|---:|']
    for set_name, per_method in aggregates.items():
        for key, label in METHODS:
            if key not in methods or key not in per_method:
                continue
            s = per_method[key]
            rows.append('| %s | %s | %d | %s | %s | %s | %s | %s (%d) | %s (%d) |' % (
                set_name, label, s['visible_frames'], _f(s['mean_iou']), _f(s['success'], True),
                _f(s['centre_error']), _f(s['reported'], True), _f(s['absent_ok'], True), s['absent_frames'],
                _f(s['hidden_mean_iou']), s['hidden_frames']))
    return '\n'.join(rows)


def sequence_table(results, methods):
    head = '| sequence | frames | ' + ' | '.join(l for k, l in METHODS if k in methods) + ' |'
    rows = [head, '|---|---:|' + '---:|' * len(methods)]
    for r in results:
        cells = [_f(r['scores'][k]['mean_iou']) if k in r['scores'] else 'failed'
                 for k, _ in METHODS if k in methods]
        rows.append('| %s | %d | %s |' % (r['name'], r['frames'], ' | '.join(cells)))
    return '\n'.join(rows)


def tracker_table(results):
    rows = ['| sequence | mean IoU | IoU ≥ 0.5 | centre err / h | box reported | no-figure ok | '
            'hidden: mean IoU (frames) | track_bag fps |', '|---|---:|---:|---:|---:|---:|---:|---:|']
    for r in results:
        s = r['scores'].get('tracker')
        if s is None:
            rows.append('| %s | failed: %s | | | | | | |' % (r['name'], r.get('tracker_error', '')))
            continue
        rows.append('| %s | %s | %s | %s | %s | %s (%d) | %s (%d) | %s |' % (
            r['name'], _f(s['mean_iou']), _f(s['success'], True), _f(s['centre_error']),
            _f(s['reported'], True), _f(s['absent_ok'], True), s['absent_frames'],
            _f(s['hidden_mean_iou']), s['hidden_frames'],
            '%.0f' % r['tracker_fps'] if r.get('tracker_fps') else '–'))
    return '\n'.join(rows)


def iou_plot(path, name, series, classes, width=760, height=260):
    """IoU over time, one line per method; hidden frames shaded grey, absent frames dark."""
    img = np.full((height, width, 3), 255, np.uint8)
    left, right, top, bottom = 40, 175, 22, 28
    pw, ph = width - left - right, height - top - bottom
    n = max(len(classes), 2)

    def px(i):
        return left + int(round(i * (pw - 1) / (n - 1)))

    def py(v):
        return top + int(round((1.0 - v) * (ph - 1)))
    for i, cls in enumerate(classes):
        if cls != 'visible':
            shade = (225, 225, 225) if cls == 'hidden' else (170, 170, 170)
            cv2.rectangle(img, (px(i), top), (px(min(i + 1, n - 1)), top + ph - 1), shade, -1)
    for v in (0.0, 0.25, 0.5, 0.75, 1.0):
        cv2.line(img, (left, py(v)), (left + pw - 1, py(v)), (200, 200, 200) if v != 0.5 else (150, 150, 150), 1)
        cv2.putText(img, '%.2f' % v, (4, py(v) + 4), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 0, 0), 1, cv2.LINE_AA)
    for i in range(0, n, max(1, n // 10)):
        cv2.putText(img, str(i), (px(i) - 6, top + ph + 14), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.rectangle(img, (left, top), (left + pw - 1, top + ph - 1), (0, 0, 0), 1)
    for row, (key, label) in enumerate(m for m in METHODS if m[0] in series):
        colour, prev = COLOURS[key], None
        for i, v in enumerate(series[key]):
            p = (px(i), py(v)) if v is not None else None
            if p and prev:
                cv2.line(img, prev, p, colour, 2 if key == 'tracker' else 1, cv2.LINE_AA)
            prev = p
        y = top + 14 + 16 * row
        cv2.line(img, (left + pw + 10, y - 4), (left + pw + 30, y - 4), colour, 2)
        cv2.putText(img, label, (left + pw + 35, y), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1, cv2.LINE_AA)
    y = top + 14 + 16 * (len(series) + 1)
    for shade, label in (((225, 225, 225), 'torso hidden'), ((170, 170, 170), 'no figure')):
        cv2.rectangle(img, (left + pw + 10, y - 10), (left + pw + 30, y), shade, -1)
        cv2.putText(img, label, (left + pw + 35, y), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1, cv2.LINE_AA)
        y += 16
    cv2.putText(img, '%s: torso box IoU per frame' % name, (left, 15), cv2.FONT_HERSHEY_SIMPLEX, 0.45,
                (0, 0, 0), 1, cv2.LINE_AA)
    cv2.imwrite(path, img)


def contact_sheet(path, frames, cols=4, count=12, tile_width=320):
    """frames: list of (index, BGR image, true box or None, tracker box or None). Samples count of them
    evenly; true box green, tracker box red."""
    if not frames:
        return False
    pick = [frames[int(round(k * (len(frames) - 1) / max(1, count - 1)))] for k in range(min(count, len(frames)))]
    tiles = []
    for index, img, truth, pred in pick:
        t = img.copy()
        for box, colour in ((truth, (0, 200, 0)), (pred, (0, 0, 255))):
            if box is not None and box[2] > 0 and box[3] > 0:
                cv2.rectangle(t, (int(box[0]), int(box[1])), (int(box[0] + box[2] - 1), int(box[1] + box[3] - 1)),
                              colour, 1)
        scale = tile_width / float(t.shape[1])
        t = cv2.resize(t, (tile_width, int(round(t.shape[0] * scale))), interpolation=cv2.INTER_AREA)
        cv2.putText(t, '#%d' % index, (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 255, 255), 1, cv2.LINE_AA)
        tiles.append(t)
    while len(tiles) % cols:
        tiles.append(np.zeros_like(tiles[0]))
    rows = [np.hstack(tiles[i:i + cols]) for i in range(0, len(tiles), cols)]
    cv2.imwrite(path, np.vstack(rows))
    return True


def replace_section(text, section):
    """Replace what stands between the accuracy markers; ValueError when they are missing."""
    pattern = re.compile(re.escape(BEGIN) + '.*?' + re.escape(END), re.S)
    if not pattern.search(text):
        raise ValueError('no "%s" ... "%s" markers' % (BEGIN, END))
    return pattern.sub(lambda _: BEGIN + '\n' + section.strip() + '\n' + END, text, count=1)
