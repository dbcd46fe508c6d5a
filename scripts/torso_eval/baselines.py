"""The baselines a user would otherwise pick, each giving a box (or None) per frame."""
import math

import cv2
import numpy as np

from .body import reference_torso_fractions

# A component smaller than this fraction of the image is noise, not a figure.
MIN_FIGURE_FRACTION = 0.002


def polygon_box(points):
    """Pixel box (x, y, w, h) covering polygon vertices given in pixel coordinates."""
    if not points:
        return None
    xs = [math.floor(p[0]) for p in points]
    ys = [math.floor(p[1]) for p in points]
    return (min(xs), min(ys), max(xs) - min(xs) + 1, max(ys) - min(ys) + 1)


def component_boxes(img, min_fraction=MIN_FIGURE_FRACTION):
    """Boxes of the 8-connected components of a binary image, largest first, those below min_fraction
    of the image left out."""
    n, _, stats, _ = cv2.connectedComponentsWithStats((img > 127).astype(np.uint8), connectivity=8)
    order = sorted(range(1, n), key=lambda k: -stats[k, cv2.CC_STAT_AREA])
    return [tuple(int(v) for v in stats[k, :4]) for k in order if stats[k, cv2.CC_STAT_AREA] >= min_fraction * img.size]


def largest_component_box(img, min_fraction=MIN_FIGURE_FRACTION):
    """Box of the largest 8-connected component of a binary image, or None."""
    boxes = component_boxes(img, min_fraction)
    return boxes[0] if boxes else None


class Anthropometric:
    """A fixed fraction of the figure's box, the fractions taken from the generator's rest pose."""

    def __init__(self, fractions=None):
        self.fractions = fractions or reference_torso_fractions()

    def __call__(self, img):
        box = largest_component_box(img)
        return None if box is None else self.torso_box(box)

    def torso_box(self, figure_box):
        top, bottom, left, right = self.fractions
        x, y, w, h = figure_box
        x0, y0 = x + int(round(left * w)), y + int(round(top * h))
        return (x0, y0, max(1, x + int(round(right * w)) - x0), max(1, y + int(round(bottom * h)) - y0))


class BlobTracks:
    """Several people, naively: the anthropometric box of every component, ids carried over from the
    last frame to the nearest box centre (greedy, closer than the old box's height), new ids for the
    rest; an id not seen in a frame is dropped. Two people merged into one blob give one box."""

    def __init__(self, fractions=None):
        self.box_of = Anthropometric(fractions).torso_box
        self.last = {}                   # track id -> torso box
        self.next_id = 1

    def __call__(self, img):
        """[(track id, torso box, confidence 1.0)] largest blob first, and the primary index (the
        largest blob, -1 when there is none)."""
        boxes = [self.box_of(b) for b in component_boxes(img)]
        centre = [(x + w / 2.0, y + h / 2.0) for x, y, w, h in boxes]
        pairs = sorted((math.hypot(c[0] - (b[0] + b[2] / 2.0), c[1] - (b[1] + b[3] / 2.0)), k, track)
                       for k, c in enumerate(centre) for track, b in self.last.items())
        ids = {}
        for dist, k, track in pairs:
            if k not in ids and track not in ids.values() and dist < self.last[track][3]:
                ids[k] = track
        for k in range(len(boxes)):
            if k not in ids:
                ids[k], self.next_id = self.next_id, self.next_id + 1
        self.last = {ids[k]: b for k, b in enumerate(boxes)}
        return [(ids[k], b, 1.0) for k, b in enumerate(boxes)], (0 if boxes else -1)


def opencv_tracker_names():
    """Which of CSRT and KCF this OpenCV build exposes to Python."""
    return [n for n in ('csrt', 'kcf') if _factory(n) is not None]


def _factory(name):
    attr = {'csrt': 'TrackerCSRT_create', 'kcf': 'TrackerKCF_create'}[name]
    if hasattr(cv2, attr):
        return getattr(cv2, attr)
    legacy = getattr(cv2, 'legacy', None)
    return getattr(legacy, attr, None) if legacy is not None else None


class OpenCVTracker:
    """CSRT or KCF, initialised with the true box on the first frame that has a torso."""

    def __init__(self, name):
        self.create = _factory(name)
        if self.create is None:
            raise RuntimeError('this OpenCV has no %s tracker in Python' % name.upper())
        self.tracker = None

    def __call__(self, img, truth_box):
        bgr = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)
        if self.tracker is None:
            if truth_box is None or truth_box[2] <= 0 or truth_box[3] <= 0:
                return None
            self.tracker = self.create()
            self.tracker.init(bgr, tuple(int(v) for v in truth_box))
            return tuple(truth_box)
        ok, box = self.tracker.update(bgr)
        if not ok:
            return None
        return tuple(int(round(v)) for v in box)
