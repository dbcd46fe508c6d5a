#!/usr/bin/python3
"""Tables and plots from bench_pipeline's JSON (--benchmark_format=json with repetitions; medians of CPU time).

  bench_report.py BENCH.json --out DIR [--label before|after]

Writes DIR/bench_table.md (per stage and end to end at four sizes, the floor, end-to-end / floor) and
DIR/time_vs_size.png, DIR/time_vs_samples.png (cv2 drawing, no matplotlib needed).
"""
import argparse
import json
import math
import os
import re

import cv2
import numpy as np

SIZES = ['160x120', '320x240', '640x480', '1280x960']
STAGES = [('BM_Floor_ThresholdFindContours', 'floor: threshold + findContours'),
          ('BM_Preprocess', 'pre-processing'),
          ('BM_ContourSampling', 'contour sampling'),
          ('BM_TriangulationAndFlowSegmentation', 'triangulation + flow segmentation'),
          ('BM_PreprocessPlusSegmentation', 'pre-processing + segmentation (Pipeline::segment)'),
          ('BM_TrackingUpdateAndMatching', 'tracking update + matching'),
          ('BM_EndToEnd', 'end to end (Pipeline::process)')]


def load(path):
    with open(path) as f:
        data = json.load(f)
    med = {}
    for b in data['benchmarks']:
        if b.get('aggregate_name') != 'median':
            continue
        name = b['run_name']
        fam, _, rest = name.partition('/')
        m = re.search(r':(\d+)', rest)  # 'size_...:1/repeats:3' -> 1
        med[(fam, int(m.group(1)))] = b
    return data, med


def us(b):
    t = b['cpu_time']
    return {'ns': t / 1000.0, 'us': t, 'ms': t * 1000.0}[b['time_unit']]


def table(med):
    lines = ['| stage | ' + ' | '.join(SIZES) + ' |', '|---|' + '---:|' * len(SIZES)]
    for fam, label in STAGES:
        cells = []
        for i in range(4):
            b = med.get((fam, i))
            cells.append('%.1f' % us(b) if b else '-')
        lines.append('| %s [us] | %s |' % (label, ' | '.join(cells)))
    cells = []
    for i in range(4):
        e, f = med.get(('BM_EndToEnd', i)), med.get(('BM_Floor_ThresholdFindContours', i))
        cells.append('%.1fx' % (us(e) / us(f)) if e and f else '-')
    lines.append('| **end to end / floor** | %s |' % ' | '.join(cells))
    samples = [med.get(('BM_TriangulationAndFlowSegmentation', i), {}).get('samples') for i in range(4)]
    lines.append('| contour samples | %s |' % ' | '.join('%d' % s if s else '-' for s in samples))
    return '\n'.join(lines)


def plot(series, xlabel, ylabel, title, path, logx=True, logy=True):
    """series: [(label, [(x, y)], bgr)]. Log-log line plot drawn with cv2."""
    W, H, L, R, T, B = 900, 600, 90, 260, 50, 70
    img = np.full((H, W, 3), 255, np.uint8)
    xs = [x for _, pts, _ in series for x, _ in pts]
    ys = [y for _, pts, _ in series for _, y in pts]
    fx = (lambda v: math.log10(v)) if logx else (lambda v: v)
    fy = (lambda v: math.log10(v)) if logy else (lambda v: v)
    x0, x1 = fx(min(xs)), fx(max(xs))
    y0, y1 = fy(min(ys)), fy(max(ys))
    x0, x1 = x0 - 0.05 * (x1 - x0 or 1), x1 + 0.05 * (x1 - x0 or 1)
    y0, y1 = y0 - 0.1 * (y1 - y0 or 1), y1 + 0.1 * (y1 - y0 or 1)
    px = lambda v: int(L + (fx(v) - x0) / (x1 - x0) * (W - L - R))
    py = lambda v: int(H - B - (fy(v) - y0) / (y1 - y0) * (H - T - B))
    cv2.rectangle(img, (L, T), (W - R, H - B), (0, 0, 0), 1)
    # decade grid on log axes
    for e in range(math.floor(y0), math.ceil(y1) + 1):
        for m in ([1, 2, 5] if logy else [1]):
            v = m * 10 ** e
            if y0 <= fy(v) <= y1:
                cv2.line(img, (L, py(v)), (W - R, py(v)), (225, 225, 225), 1)
                cv2.putText(img, '%g' % v, (5, py(v) + 5), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    for v in sorted(set(xs)):
        cv2.line(img, (px(v), T), (px(v), H - B), (235, 235, 235), 1)
        cv2.putText(img, '%g' % v, (px(v) - 20, H - B + 20), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1, cv2.LINE_AA)
    for k, (label, pts, color) in enumerate(series):
        pts = sorted(pts)
        for (a, b), (c, d) in zip(pts, pts[1:]):
            cv2.line(img, (px(a), py(b)), (px(c), py(d)), color, 2, cv2.LINE_AA)
        for a, b in pts:
            cv2.circle(img, (px(a), py(b)), 4, color, -1, cv2.LINE_AA)
        cv2.line(img, (W - R + 10, T + 20 + 22 * k), (W - R + 35, T + 20 + 22 * k), color, 2)
        cv2.putText(img, label, (W - R + 40, T + 25 + 22 * k), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (0, 0, 0), 1,
                    cv2.LINE_AA)
    cv2.putText(img, title, (L, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, xlabel, (L + 150, H - 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, ylabel, (5, T - 10), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.imwrite(path, img)


COLORS = [(0, 0, 0), (200, 0, 0), (0, 150, 0), (0, 0, 220), (150, 0, 150), (0, 140, 200), (120, 120, 0)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('json')
    ap.add_argument('--out', required=True)
    ap.add_argument('--label', default='')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    data, med = load(a.json)
    pixels = [160 * 120, 320 * 240, 640 * 480, 1280 * 960]
    md = table(med)
    with open(os.path.join(a.out, 'bench_table.md'), 'w') as f:
        f.write(md + '\n')
    print(md)
    series = []
    for k, (fam, label) in enumerate(STAGES):
        pts = [(pixels[i], us(med[(fam, i)])) for i in range(4) if (fam, i) in med]
        if pts:
            series.append((label.split(' (')[0][:30], pts, COLORS[k % len(COLORS)]))
    # linear reference through the end-to-end 160x120 point
    if ('BM_EndToEnd', 0) in med:
        e0 = us(med[('BM_EndToEnd', 0)])
        series.append(('linear in pixels (ref)', [(p, e0 * p / pixels[0]) for p in pixels], (170, 170, 170)))
    suffix = ('_' + a.label) if a.label else ''
    plot(series, 'image size [pixels] (160x120 ... 1280x960)', 'CPU time per frame [us], median',
         'torso_tracker: time vs image size %s' % a.label, os.path.join(a.out, 'time_vs_size%s.png' % suffix))
    pts = sorted((b['samples'], us(b)) for (fam, _), b in med.items() if fam == 'BM_SegmentVsSamples')
    if pts:
        n0, t0 = pts[0]
        ref = [(n, t0 * (n * math.log(n)) / (n0 * math.log(n0))) for n, _ in pts]
        plot([('Pipeline::segment 640x480', pts, (200, 0, 0)), ('n log n (ref)', ref, (170, 170, 170))],
             'contour samples (spacing 8 ... 1 px)', 'CPU time per frame [us], median',
             'torso_tracker: time vs contour samples %s' % a.label,
             os.path.join(a.out, 'time_vs_samples%s.png' % suffix))
        with open(os.path.join(a.out, 'samples_table.md'), 'w') as f:
            f.write('| samples | Pipeline::segment [us] |\n|---:|---:|\n')
            for n, t in pts:
                f.write('| %d | %.1f |\n' % (n, t))


if __name__ == '__main__':
    main()
