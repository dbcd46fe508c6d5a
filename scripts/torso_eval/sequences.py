"""Sequences: a motion (or a scene of several people), a seed and a corruption spec rendered frame by
frame, and the standard sets."""
import math
from dataclasses import dataclass

import numpy as np

from . import corrupt
from .body import NOISE, box_of_mask, render, render_scene
from .motions import FPS, MOTIONS, SCENES

START_SECS = 1600000000                  # fixed stamp of frame 0, so bags are byte-for-byte reproducible


@dataclass
class SequenceSpec:
    name: str
    motion: str
    frames: int
    seed: int
    corrupt: str = 'none'
    width: int = 320
    height: int = 240


def stamp_ns(index):
    """Stamp of a frame at 30 Hz, in integer nanoseconds."""
    return START_SECS * 10 ** 9 + index * 10 ** 9 // int(FPS)


def variation(seed, person=0):
    # Person 0 keeps the stream of a single motion, so a scene's first person varies as a motion does.
    rng = np.random.default_rng([seed, 7919] if person == 0 else [seed, 7919, person])
    return {'speed': float(rng.uniform(0.9, 1.1)), 'phase': float(rng.uniform(0.0, 2 * math.pi))}


def persons(motion):
    """How many figures a motion (1) or a scene has."""
    if motion in MOTIONS:
        return 1
    if motion in SCENES:
        return SCENES[motion][2]
    raise ValueError('unknown motion %r (known: %s)' % (motion, ', '.join(list(MOTIONS) + list(SCENES))))


def _render(spec, labels=False):
    """Yield (silhouette, truth, [truth per person] or None, [figure box per figure], labels) per frame;
    labels is None, or with labels=True {'parts': part label image, 'persons': person image or None}."""
    if spec.motion in MOTIONS:
        func, v = MOTIONS[spec.motion][0], variation(spec.seed)
        for i in range(spec.frames):
            out = render(func(i, spec.frames, v), spec.width, spec.height, labels=labels)
            yield out[0], out[1], None, [box_of_mask(out[0])], {'parts': out[2], 'persons': None} if labels else None
        return
    func, vs = SCENES[spec.motion][0], [variation(spec.seed, k) for k in range(persons(spec.motion))]
    for i in range(spec.frames):
        out = render_scene(func(i, spec.frames, vs), spec.width, spec.height, labels=labels)
        sil, people = out[:2]
        for k, p in enumerate(people):
            p['id'] = k + 1
        # The top level is person 1's, so what reads one figure reads a scene too.
        yield (sil, dict(people[0], persons=people), people, [p['figure_box'] for p in people],
               {'parts': out[2], 'persons': out[3]} if labels else None)


# Nothing to find in an empty frame: the right answer is "no torso".
DROPPED = {'dropped': True, 'figure_present': False, 'torso_present': False, 'torso_box': [0, 0, 0, 0],
           'visible_fraction': 0.0}


def _frames(spec, labels):
    persons(spec.motion)                 # unknown names fail before the first frame
    corruptions = corrupt.parse(spec.corrupt)
    for i, (sil, truth, people, boxes, lab) in enumerate(_render(spec, labels)):
        truth['index'] = i
        truth['stamp_ns'] = stamp_ns(i)
        if corruptions:
            sil, dropped = corrupt.apply(sil, boxes, corruptions, spec.seed, i)
            if dropped:
                for t in [truth] + (people or []):
                    t.update(DROPPED)
                    if 'figure_box' in t:
                        t['figure_box'] = [0, 0, 0, 0]
            if labels:
                # Removed pixels are background; added white pixels that are no figure's are noise.
                white = sil > 0
                lab['parts'] = np.where(white, np.where(lab['parts'] > 0, lab['parts'], NOISE), 0).astype(np.uint8)
                if lab['persons'] is not None:
                    lab['persons'] = np.where(white, lab['persons'], 0).astype(np.uint8)
        yield (i, sil, truth, lab) if labels else (i, sil, truth)


def frames(spec):
    """Yield (index, silhouette uint8 0/255, truth dict) for a sequence. For a scene, the truth dict
    also has 'persons': one dict per person (ids 1..n, stable), each as render_scene() makes it."""
    return _frames(spec, False)


def labelled_frames(spec):
    """frames() with a fourth value per frame: {'parts': uint8 image, 'persons': uint8 image or None}.
    parts: per pixel of the final (possibly corrupted) silhouette the visible part (body.PART_VALUES:
    1 torso, 2 pelvis, 3 head and neck, 4 arm_l, 5 arm_r, 6 leg_l, 7 leg_r), 8 (body.NOISE) for a white
    pixel that belongs to no figure, 0 for black (also where a corruption removed figure pixels);
    persons (scenes only): 0 or the person id of the front-most figure there (corruption noise 0)."""
    return _frames(spec, True)


def standard_set(width=320, height=240):
    """The evaluation set: every motion and every scene, clean and with the standard corruptions."""
    out = []
    everything = [(name, entry[1]) for name, entry in list(MOTIONS.items()) + list(SCENES.items())]
    for k, (motion, n) in enumerate(everything):
        out.append(SequenceSpec(motion + '_clean', motion, n, 100 + k, 'none', width, height))
        out.append(SequenceSpec(motion + '_noisy', motion, n, 200 + k, 'standard', width, height))
    return out


def quick_set(width=320, height=240):
    """Short sequences for CI: easy, occluded+noisy, turning, and two people crossing."""
    return [SequenceSpec('walk_across_clean_q', 'walk_across', 45, 100, 'none', width, height),
            SequenceSpec('genie_noisy_q', 'genie', 45, 204, 'standard', width, height),
            SequenceSpec('tharp_clean_q', 'tharp', 45, 105, 'none', width, height),
            SequenceSpec('cross_two_clean_q', 'cross_two', 60, 107, 'none', width, height)]


DEMO = SequenceSpec('demo', 'walk_across', 90, 1, 'light')
