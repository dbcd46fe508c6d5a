"""Seeded corruptions of a silhouette, modelled on background-subtraction failures.

A spec is a comma-separated list of name[:strength] or a preset name, e.g. "ragged,holes:2,drop:0.05"
or "standard". Corruptions are applied in a fixed order (ragged, holes, blobs, bars, salt, drop) whatever
the order in the spec, and each draws from its own random stream seeded by (seed, frame, corruption), so
adding one corruption does not change what the others do.
"""
import cv2
import numpy as np

DEFAULT_STRENGTH = {'ragged': 1.0, 'holes': 2, 'blobs': 2, 'bars': 1, 'salt': 0.004, 'drop': 0.03}
ORDER = ('ragged', 'holes', 'blobs', 'bars', 'salt', 'drop')
PRESETS = {
    'none': '',
    'light': 'ragged:0.7,holes:1,blobs:1,drop:0.02',
    'standard': 'ragged:1,holes:2,blobs:2,bars:1,salt:0.004,drop:0.03',
    'heavy': 'ragged:1.5,holes:3,blobs:3,bars:2,salt:0.01,drop:0.06',
}
HELP = ('ragged[:s] edge noise of amplitude s; holes[:k] up to k holes inside the figures; '
        'blobs[:k] up to k blobs and bars[:k] up to k bars away from the figures; '
        'salt[:p] fraction p of pixels flipped; drop[:p] probability of an all-black frame; '
        'presets: ' + ', '.join('%s=%s' % (k, v or '-') for k, v in PRESETS.items()))


def parse(spec):
    """Spec string -> {name: strength}. Raises ValueError naming the bad item."""
    spec = (spec or '').strip()
    if spec in PRESETS:
        spec = PRESETS[spec]
    out = {}
    for item in filter(None, (s.strip() for s in spec.split(','))):
        name, _, value = item.partition(':')
        if name in PRESETS and not value:
            out.update(parse(PRESETS[name]))
            continue
        if name not in DEFAULT_STRENGTH:
            raise ValueError('unknown corruption %r (known: %s)' % (name, ', '.join(ORDER)))
        try:
            out[name] = type(DEFAULT_STRENGTH[name])(value) if value else DEFAULT_STRENGTH[name]
        except ValueError:
            raise ValueError('bad strength %r for corruption %r' % (value, name)) from None
    return out


def _away_from(boxes, shape, margin):
    """Mask of the pixels at least margin away from every box (x, y, w, h)."""
    h, w = shape
    ok = np.full(shape, 255, np.uint8)
    for x, y, bw, bh in boxes:
        if bw > 0:
            cv2.rectangle(ok, (max(0, x - margin), max(0, y - margin)),
                          (min(w - 1, x + bw + margin), min(h - 1, y + bh + margin)), 0, -1)
    return ok


def _random_point(rng, mask):
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        return None
    k = rng.integers(len(xs))
    return int(xs[k]), int(ys[k])


def apply(sil, figure_boxes, spec, seed, frame):
    """Corrupt one silhouette. Returns (image, dropped). figure_boxes: the clean box of each figure in
    it (a list of one for a single figure); blobs and bars keep their margin from each of them."""
    img = sil.copy()
    h, w = img.shape
    unit = h / 240.0                       # sizes are given for 240 rows and scale with the image
    codes = {name: k for k, name in enumerate(ORDER)}
    for name in ORDER:
        if name not in spec:
            continue
        s = spec[name]
        rng = np.random.default_rng([seed, frame, codes[name]])
        if name == 'ragged':
            noise = rng.normal(0.0, 1.0, (max(2, h // 4), max(2, w // 4))).astype(np.float32)
            noise = cv2.resize(noise, (w, h), interpolation=cv2.INTER_LINEAR)
            soft = cv2.GaussianBlur(img.astype(np.float32) / 255.0, (0, 0), 1.2 * unit * s)
            # Only the band along the outline moves; elsewhere the noise would leave specks.
            band = (soft > 0.01) & (soft < 0.99)
            img = np.where(band, np.where(soft + 0.3 * s * noise > 0.5, 255, 0), img).astype(np.uint8)
        elif name == 'holes':
            inside = cv2.erode(img, np.ones((3, 3), np.uint8), iterations=max(1, int(3 * unit)))
            for _ in range(rng.integers(0, s + 1)):
                p = _random_point(rng, inside)
                if p is None:
                    break
                axes = tuple(int(a) for a in rng.uniform(2, 6, 2) * unit)
                cv2.ellipse(img, p, axes, float(rng.uniform(0, 180)), 0, 360, 0, -1)
        elif name in ('blobs', 'bars'):
            free = _away_from(figure_boxes, (h, w), int(15 * unit))
            extra = np.zeros_like(img)
            for _ in range(rng.integers(0, s + 1)):
                p = _random_point(rng, free)
                if p is None:
                    break
                if name == 'blobs':
                    axes = tuple(int(a) for a in rng.uniform(4, 14, 2) * unit)
                    cv2.ellipse(extra, p, axes, float(rng.uniform(0, 180)), 0, 360, 255, -1)
                else:
                    length, thick = rng.uniform(0.15, 0.45) * w, rng.uniform(2, 5) * unit
                    horizontal = rng.random() < 0.5
                    dx, dy = (length, thick) if horizontal else (thick, length * h / w)
                    cv2.rectangle(extra, p, (int(p[0] + dx), int(p[1] + dy)), 255, -1)
            # Shapes that would run into the figure are cut back to the margin.
            img = cv2.bitwise_or(img, cv2.bitwise_and(extra, free))
        elif name == 'salt':
            flip = rng.random((h, w)) < s
            img[flip] = 255 - img[flip]
        elif name == 'drop':
            if rng.random() < s:
                return np.zeros_like(img), True
    return img, False
