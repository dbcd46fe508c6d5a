"""Markdown tables, PNG plots (drawn with cv2, no matplotlib) and the README accuracy section."""
import re

import cv2
import numpy as np

METHODS = (('tracker', 'torso_tracker'), ('thesis', 'torso_tracker, thesis variant'),
           ('largest_segment', 'largest segment'),
           ('anthropometric', 'anthropometric box'), ('csrt', 'CSRT'), ('kcf', 'KCF'))
COLOURS = {'tracker': (40, 40, 230), 'thesis': (140, 140, 140), 'largest_segment': (0, 160, 255),
           'anthropometric': (200, 120, 0), 'csrt': (60, 170, 60), 'kcf': (170, 60, 170)}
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


PIXEL_PART_HEAD = ('| sequence | variant | frames | purity | label acc. | torso isolated | IoU torso | IoU head | '
                   'IoU arm | IoU leg | torso seg. precision | torso seg. IoU | coverage | box mean IoU |')


def pixel_parts_table(rows):
    """Body parts in pixels. rows: (sequence or set, variant label, parts.scores() dict or {}, labels
    on, box mean IoU or None); with labels off the label columns are '–'."""
    out = [PIXEL_PART_HEAD, '|---|---|' + '---:|' * 12]
    for name, variant, s, labels_on, box in rows:
        if not s:
            out.append('| %s | %s | 0 | | | | | | | | | | | %s |' % (name, variant, _f(box)))
            continue
        lab = _f if labels_on else (lambda v: '–')
        out.append('| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |' % (
            name, variant, s['frames'], _f(s['purity']), lab(s['label_accuracy']), _f(s['torso_isolated'], True),
            lab(s['iou']['torso']), lab(s['iou']['head']), lab(s['iou']['arm']), lab(s['iou']['leg']),
            _f(s['torso_segment_precision']), _f(s['torso_segment_iou']), _f(s['coverage'], True), _f(box)))
    return '\n'.join(out)


def confusion_table(conf):
    """parts.scores()['confusion'] as row shares (true part x given label), with the pixels per row."""
    out = ['| true part \\ label | ' + ' | '.join(conf['columns']) + ' | pixels |',
           '|---|' + '---:|' * (len(conf['columns']) + 1)]
    for row, shares, pixels in zip(conf['rows'], conf['row_shares'], conf['pixels']):
        out.append('| %s | %s | %d |' % (row, ' | '.join('%.0f%%' % (100 * v) for v in shares), sum(pixels)))
    return '\n'.join(out)


# Part label image colours (BGR): background, torso, pelvis, head, arm_l, arm_r, leg_l, leg_r, noise.
PART_PALETTE = np.array([(0, 0, 0), (40, 40, 230), (130, 130, 255), (0, 200, 255), (200, 120, 0),
                         (255, 200, 90), (60, 160, 60), (150, 230, 150), (150, 150, 150)], np.uint8)
SEGMENT_PALETTE = np.array([(75, 25, 230), (75, 180, 60), (25, 225, 255), (200, 130, 0), (48, 130, 245),
                            (180, 30, 145), (240, 240, 70), (230, 50, 240), (60, 245, 210), (212, 190, 250),
                            (128, 128, 0), (40, 110, 170)], np.uint8)


def parts_strip(path, columns, rows, scale=2, pad=10):
    """A strip of frames: per column (a frame) the true part colours on top, then one row per variant
    with the tracker's segments (a colour per segment, its label written on it; the torso segment
    outlined in white). columns: [(title, part label image, crop box (x, y, w, h))]; rows: [(variant
    label, [segment image (int, -1 none) per column], [[segment label text] per column], [torso
    segment index per column])]. Figure pixels only (noise and background black)."""
    if not columns:
        return False
    tiles_per_row = []
    figure = [(lab >= 1) & (lab <= 7) for _, lab, _ in columns]

    def crop(img, box):
        x, y, w, h = box
        c = img[y:y + h, x:x + w]
        return cv2.resize(c, (w * scale, h * scale), interpolation=cv2.INTER_NEAREST)
    top = []
    for (title, lab, box), fig in zip(columns, figure):
        t = crop(PART_PALETTE[np.where(fig | (lab == 8), lab, 0)], box)
        _text_colour(t, title, (3, 12), (255, 255, 255))
        top.append(t)
    tiles_per_row.append(('ground truth', top))
    for label, segs, texts, torso in rows:
        tiles = []
        for k, ((_, lab, box), fig) in enumerate(zip(columns, figure)):
            seg = segs[k]
            img = np.zeros(lab.shape + (3,), np.uint8)
            on = fig & (seg >= 0)
            img[on] = SEGMENT_PALETTE[seg[on] % len(SEGMENT_PALETTE)]
            img[fig & (seg < 0)] = (255, 255, 255)
            t = crop(img, box)
            if 0 <= torso[k]:
                m = crop(((seg == torso[k]) & fig).astype(np.uint8), box)
                contours, _ = cv2.findContours(m, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
                cv2.drawContours(t, contours, -1, (255, 255, 255), 1)
            x0, y0 = box[0], box[1]
            for j, text in enumerate(texts[k]):
                ys, xs = np.nonzero((seg == j) & fig)
                if len(xs) and text:
                    org = (int((xs.mean() - x0) * scale) - 3 * len(text), int((ys.mean() - y0) * scale) + 4)
                    _text_colour(t, text, org, (0, 0, 0), 0.35, 3)
                    _text_colour(t, text, org, (255, 255, 255), 0.35, 1)
            tiles.append(t)
        tiles_per_row.append((label, tiles))
    lines = []
    for label, tiles in tiles_per_row:
        h = max(t.shape[0] for t in tiles)
        row = []
        for t in tiles:
            t = cv2.copyMakeBorder(t, 0, h - t.shape[0], 0, 0, cv2.BORDER_CONSTANT, value=(0, 0, 0))
            row += [t, np.full((h, pad, 3), 255, np.uint8)]
        body = np.hstack(row[:-1])
        head = np.full((18, body.shape[1], 3), 255, np.uint8)
        _text(head, label, (2, 13), 0.45)
        lines += [head, body]
    width = max(l.shape[1] for l in lines)
    lines = [cv2.copyMakeBorder(l, 0, 0, 0, width - l.shape[1], cv2.BORDER_CONSTANT, value=(255, 255, 255))
             for l in lines]
    _write(path, np.vstack(lines))
    return True


def _text_colour(img, text, org, colour, scale=0.4, thickness=1):
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv2.LINE_AA)


def replace_section(text, section):
    """Replace what stands between the accuracy markers; ValueError when they are missing."""
    pattern = re.compile(re.escape(BEGIN) + '.*?' + re.escape(END), re.S)
    if not pattern.search(text):
        raise ValueError('no "%s" ... "%s" markers' % (BEGIN, END))
    return pattern.sub(lambda _: BEGIN + '\n' + section.strip() + '\n' + END, text, count=1)
