"""Sequences: a motion, a seed and a corruption spec rendered frame by frame, and the standard sets."""
import math
from dataclasses import dataclass

import numpy as np

from . import corrupt
from .body import box_of_mask, render
from .motions import FPS, MOTIONS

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


def variation(seed):
    rng = np.random.default_rng([seed, 7919])
    return {'speed': float(rng.uniform(0.9, 1.1)), 'phase': float(rng.uniform(0.0, 2 * math.pi))}


def frames(spec):
    """Yield (index, silhouette uint8 0/255, truth dict) for a sequence."""
    if spec.motion not in MOTIONS:
        raise ValueError('unknown motion %r (known: %s)' % (spec.motion, ', '.join(MOTIONS)))
    func = MOTIONS[spec.motion][0]
    corruptions = corrupt.parse(spec.corrupt)
    v = variation(spec.seed)
    for i in range(spec.frames):
        sil, truth = render(func(i, spec.frames, v), spec.width, spec.height)
        truth['index'] = i
        truth['stamp_ns'] = stamp_ns(i)
        if corruptions:
            sil, dropped = corrupt.apply(sil, box_of_mask(sil), corruptions, spec.seed, i)
            if dropped:
                # Nothing to find in an empty frame: the right answer is "no torso".
                truth.update(dropped=True, figure_present=False, torso_present=False, torso_box=[0, 0, 0, 0],
                             visible_fraction=0.0)
        yield i, sil, truth


def standard_set(width=320, height=240):
    """The evaluation set: every motion clean and with the standard corruptions."""
    out = []
    for k, (motion, (_, n, _)) in enumerate(MOTIONS.items()):
        out.append(SequenceSpec(motion + '_clean', motion, n, 100 + k, 'none', width, height))
        out.append(SequenceSpec(motion + '_noisy', motion, n, 200 + k, 'standard', width, height))
    return out


def quick_set(width=320, height=240):
    """Three short sequences for CI: easy, occluded+noisy, and turning."""
    return [SequenceSpec('walk_across_clean_q', 'walk_across', 45, 100, 'none', width, height),
            SequenceSpec('genie_noisy_q', 'genie', 45, 204, 'standard', width, height),
            SequenceSpec('tharp_clean_q', 'tharp', 45, 105, 'none', width, height)]


DEMO = SequenceSpec('demo', 'walk_across', 90, 1, 'light')
