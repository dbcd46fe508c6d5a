"""Sequences with nobody in them (issue 14): figures that are not people — blobs, bars, speckle noise,
empty frames — for fitting and checking the "nobody there" rule (no box, or a confidence below 0.1).

Each kind draws from its own random stream per seed; the objects drift across the image so that the
tracker confirms tracks on them (the hard case). The truth of every frame is "no figure, no torso"."""
import cv2
import numpy as np

from .sequences import stamp_ns

KINDS = ('blobs', 'bars', 'noise', 'empty', 'mixed')


def _truth(i):
    return {'index': i, 'stamp_ns': stamp_ns(i), 'dropped': False, 'figure_present': False,
            'torso_present': False, 'torso_box': [0, 0, 0, 0], 'visible_fraction': 0.0}


def frames(kind, seed, n, width=320, height=240):
    """Yield (index, silhouette uint8 0/255, truth) for n frames of one non-person sequence."""
    if kind not in KINDS:
        raise ValueError('unknown non-person kind %r (known: %s)' % (kind, ', '.join(KINDS)))
    rng = np.random.default_rng([seed, 4241, KINDS.index(kind)])
    unit = height / 240.0
    objs = []
    n_blobs = {'blobs': rng.integers(1, 4), 'mixed': rng.integers(1, 3)}.get(kind, 0)
    n_bars = {'bars': rng.integers(1, 3), 'mixed': 1}.get(kind, 0)
    for _ in range(n_blobs):
        objs.append(('blob', rng.uniform(0, width), rng.uniform(0, height), rng.uniform(-2, 2), rng.uniform(-1, 1),
                     rng.uniform(8, 45) * unit, rng.uniform(8, 45) * unit, rng.uniform(0, 180)))
    for _ in range(n_bars):
        horizontal = rng.random() < 0.5
        length, thick = rng.uniform(0.2, 0.7) * (width if horizontal else height), rng.uniform(3, 14) * unit
        objs.append(('bar', rng.uniform(0, width), rng.uniform(0, height), rng.uniform(-2, 2), rng.uniform(-1, 1),
                     length if horizontal else thick, thick if horizontal else length, 0.0))
    salt = {'noise': rng.uniform(0.005, 0.03), 'mixed': 0.004}.get(kind, 0.0)
    for i in range(n):
        img = np.zeros((height, width), np.uint8)
        for shape, x, y, vx, vy, a, b, ang in objs:
            cx, cy = (x + vx * i) % width, (y + vy * i) % height
            if shape == 'blob':
                wob = 1.0 + 0.1 * np.sin(0.3 * i)
                cv2.ellipse(img, (int(cx), int(cy)), (int(a * wob), int(b / wob)), ang + i, 0, 360, 255, -1)
            else:
                cv2.rectangle(img, (int(cx - a / 2), int(cy - b / 2)), (int(cx + a / 2), int(cy + b / 2)), 255, -1)
        if salt:
            frng = np.random.default_rng([seed, 4241, KINDS.index(kind), i])
            flip = frng.random((height, width)) < salt
            img[flip] = 255 - img[flip]
        yield i, img, _truth(i)
