"""Markdown tables, PNG plots (drawn with cv2, no matplotlib) and the README accuracy section."""
import re

import cv2
import numpy as np

METHODS = (('tracker', 'torso_tracker'), ('largest_segment', 'largest segment'),
           ('anthropometric', 'anthropometric box'), ('csrt', 'CSRT'), ('kcf', 'KCF'))
COLOURS = {'tracker': (40, 40, 230), 'largest_segment': (0, 160, 255), 'anthropometric': (200, 120, 0),
           'csrt': (60, 170, 60), 'kcf': (170, 60, 170)}
BEGIN, END = '<!-- accuracy:begin -->', '<!-- accuracy:end -->'


def _write(path, img):
    # The plots are committed (docs/evaluation): smallest PNG, however long it takes.
    cv2.imwrite(path, img, [cv2.IMWRITE_PNG_COMPRESSION, 9])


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


MULTI_METHODS = (('tracker', 'torso_tracker'), ('anthropometric', 'anthropometric box per blob'))
PERSON_COLOURS = ((40, 40, 230), (200, 120, 0), (60, 170, 60), (170, 60, 170), (0, 160, 255))
PART_COLOURS = {'head': (0, 160, 255), 'arm': (200, 120, 0), 'leg': (60, 170, 60)}
HIDDEN_SHADE, ABSENT_SHADE = (225, 225, 225), (170, 170, 170)


def several_people_table(rows):
    """rows: (sequence or set, method key, persons, multi_score() dict, track_bag fps or None); a
    score of None is a failed run, with the reason in place of persons."""
    out = ['| sequence | method | persons | visible pairs | mean IoU | IoU ≥ 0.5 | hidden: mean IoU (pairs) | '
           'misses | false pos. | ID switches | MOTA | primary changes | track_bag fps |',
           '|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    labels = dict(MULTI_METHODS)
    for name, key, persons, s, fps in rows:
        if s is None:
            out.append('| %s | %s | failed: %s | | | | | | | | | | |' % (name, labels[key], persons))
            continue
        out.append('| %s | %s | %d | %d | %s | %s | %s (%d) | %d | %d | %d | %s | %d | %s |' % (
            name, labels[key], persons, s['visible_pairs'], _f(s['mean_iou']), _f(s['success'], True),
            _f(s['hidden_mean_iou']), s['hidden_pairs'], s['misses'], s['false_positives'], s['id_switches'],
            _f(s['mota']), s['primary_changes'], '%.0f' % fps if fps else '–'))
    return '\n'.join(out)


def class_shading(classes):
    """Per-frame shading of iou_plot: hidden frames light grey, no-figure frames dark."""
    return [None if c == 'visible' else HIDDEN_SHADE if c == 'hidden' else ABSENT_SHADE for c in classes]


SHADING_LEGEND = ((HIDDEN_SHADE, 'torso hidden'), (ABSENT_SHADE, 'no figure'))


def _text(img, text, org, scale=0.4):
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), 1, cv2.LINE_AA)


def line_plot(path, title, lines, n, shade=(), legend=(), marks=(), width=760, height=260):
    """Values in 0..1 over frames 0..n-1, drawn with cv2.

    lines: [(label, BGR, values with None for gaps, thickness)]; shade: a BGR colour or None per frame,
    drawn behind the lines; legend: extra (BGR, label) boxes explaining the shading; marks: (frame, BGR)
    ticks drawn along the top edge (events such as identity switches)."""
    img = np.full((height, width, 3), 255, np.uint8)
    left, right, top, bottom = 40, 175, 22, 28
    pw, ph = width - left - right, height - top - bottom
    n = max(n, 2)

    def px(i):
        return left + int(round(i * (pw - 1) / (n - 1)))

    def py(v):
        return top + int(round((1.0 - v) * (ph - 1)))
    for i, colour in enumerate(shade):
        if colour is not None:
            cv2.rectangle(img, (px(i), top), (px(min(i + 1, n - 1)), top + ph - 1), colour, -1)
    for v in (0.0, 0.25, 0.5, 0.75, 1.0):
        cv2.line(img, (left, py(v)), (left + pw - 1, py(v)), (200, 200, 200) if v != 0.5 else (150, 150, 150), 1)
        _text(img, '%.2f' % v, (4, py(v) + 4), 0.35)
    for i in range(0, n, max(1, n // 10)):
        _text(img, str(i), (px(i) - 6, top + ph + 14), 0.35)
    cv2.rectangle(img, (left, top), (left + pw - 1, top + ph - 1), (0, 0, 0), 1)
    for i, colour in marks:
        cv2.line(img, (px(i), top), (px(i), top + 12), colour, 2)
    y = top + 14
    for label, colour, values, thickness in lines:
        prev = None
        for i, v in enumerate(values):
            p = (px(i), py(v)) if v is not None else None
            if p and prev:
                cv2.line(img, prev, p, colour, thickness, cv2.LINE_AA)
            prev = p
        cv2.line(img, (left + pw + 10, y - 4), (left + pw + 30, y - 4), colour, thickness)
        _text(img, label, (left + pw + 35, y))
        y += 16
    y += 16
    for colour, label in legend:
        cv2.rectangle(img, (left + pw + 10, y - 10), (left + pw + 30, y), colour, -1)
        _text(img, label, (left + pw + 35, y))
        y += 16
    _text(img, title, (left, 15), 0.45)
    _write(path, img)


def iou_plot(path, name, series, classes):
    """IoU over time, one line per method; hidden frames shaded grey, absent frames dark."""
    lines = [(label, COLOURS[key], series[key], 2 if key == 'tracker' else 1)
             for key, label in METHODS if key in series]
    line_plot(path, '%s: torso box IoU per frame' % name, lines, len(classes), class_shading(classes),
              SHADING_LEGEND)


def persons_plot(path, name, persons, n):
    """Several people: per person the tracker's torso IoU (thick; gaps where the torso is not in the
    image) and the true visible fraction (thin), a tick on top at each identity switch.
    persons: [(person id, IoU per frame, visible fraction per frame, frames with a switch)]."""
    lines, marks = [], []
    for k, (person, ious, visible, switches) in enumerate(persons):
        colour = PERSON_COLOURS[k % len(PERSON_COLOURS)]
        pale = tuple(int(c + (255 - c) * 0.55) for c in colour)
        lines += [('person %d IoU' % person, colour, ious, 2), ('person %d visible' % person, pale, visible, 1)]
        marks += [(i, colour) for i in switches]
    line_plot(path, '%s: torso IoU per person (ticks: identity switches)' % name, lines, n, marks=marks)


def parts_plot(path, name, series, classes):
    """Per-frame IoU of the labelled head / arm / leg boxes (gaps: not scored in that frame)."""
    lines = [(part, PART_COLOURS[part], series[part], 1 if part != 'head' else 2) for part in PART_COLOURS]
    line_plot(path, '%s: body part box IoU per frame' % name, lines, len(classes), class_shading(classes),
              SHADING_LEGEND)


def parts_bar_chart(path, rows, width=760):
    """Horizontal bars: per row (sequence or pooled set) the mean IoU of head, arm and leg.
    rows: [(label, {part: mean IoU or None})]."""
    bar, gap, left, right, top = 7, 8, 170, 30, 34
    height = top + len(rows) * (3 * bar + gap) + 24
    img = np.full((height, width, 3), 255, np.uint8)
    pw = width - left - right

    def px(v):
        return left + int(round(v * (pw - 1)))
    for v in (0.0, 0.25, 0.5, 0.75, 1.0):
        cv2.line(img, (px(v), top - 4), (px(v), height - 20), (200, 200, 200) if v != 0.5 else (150, 150, 150), 1)
        _text(img, '%.2f' % v, (px(v) - 12, height - 6), 0.35)
    y = top
    for label, means in rows:
        _text(img, label, (6, y + 2 * bar))
        for k, part in enumerate(PART_COLOURS):
            v = means.get(part)
            if v is not None:
                cv2.rectangle(img, (left, y + k * bar), (max(left + 1, px(v)), y + (k + 1) * bar - 2),
                              PART_COLOURS[part], -1)
        y += 3 * bar + gap
    _text(img, 'body parts: mean IoU of the labelled segments\' box', (6, 18), 0.45)
    x = width - right - 3 * 80
    for part, colour in PART_COLOURS.items():
        cv2.rectangle(img, (x, 8), (x + 20, 18), colour, -1)
        _text(img, part, (x + 25, 18))
        x += 80
    _write(path, img)


def contact_sheet(path, frames, cols=4, count=12, tile_width=320):
    """frames: list of (index, BGR image, true boxes, tracker boxes), each list of (box, label or None).
    Samples count of them evenly; true boxes green, tracker boxes red, labels (ids) next to them."""
    if not frames:
        return False
    pick = [frames[int(round(k * (len(frames) - 1) / max(1, count - 1)))] for k in range(min(count, len(frames)))]
    tiles = []
    for index, img, truths, preds in pick:
        t = img.copy()
        for boxes, colour, below in ((truths, (0, 200, 0), True), (preds, (0, 0, 255), False)):
            for box, label in boxes:
                if box is None or box[2] <= 0 or box[3] <= 0:
                    continue
                x0, y0, x1, y1 = int(box[0]), int(box[1]), int(box[0] + box[2] - 1), int(box[1] + box[3] - 1)
                cv2.rectangle(t, (x0, y0), (x1, y1), colour, 1)
                if label is not None:
                    cv2.putText(t, str(label), (x0, y1 + 11 if below else y0 - 2), cv2.FONT_HERSHEY_SIMPLEX,
                                0.35, colour, 1, cv2.LINE_AA)
        scale = tile_width / float(t.shape[1])
        t = cv2.resize(t, (tile_width, int(round(t.shape[0] * scale))), interpolation=cv2.INTER_AREA)
        cv2.putText(t, '#%d' % index, (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 255, 255), 1, cv2.LINE_AA)
        tiles.append(t)
    while len(tiles) % cols:
        tiles.append(np.zeros_like(tiles[0]))
    rows = [np.hstack(tiles[i:i + cols]) for i in range(0, len(tiles), cols)]
    _write(path, np.vstack(rows))
    return True


def replace_section(text, section):
    """Replace what stands between the accuracy markers; ValueError when they are missing."""
    pattern = re.compile(re.escape(BEGIN) + '.*?' + re.escape(END), re.S)
    if not pattern.search(text):
        raise ValueError('no "%s" ... "%s" markers' % (BEGIN, END))
    return pattern.sub(lambda _: BEGIN + '\n' + section.strip() + '\n' + END, text, count=1)
