#!/usr/bin/python3
"""Render a camera-like bag for the camera front end: the generator's figure, in grey levels, over a
textured, slowly changing colour background with a cast shadow and sensor noise.

Writes /camera/image_raw (sensor_msgs/Image, bgr8), /torso_ground_truth (torso_tracker/TorsoStamped,
exactly as in the silhouette bags of generate_sequences.py) and /sequence_info (JSON). A scene of several
people (--motion cross_two, three_people, meet_part) also writes /torsos_ground_truth (TorsoArray, track_id =
the person's id, as generate_sequences.py does); each person wears clothes of their own colours (shirt and
trousers drawn from the seed), nearer people are drawn over further ones. The first
--lead-in frames show the background alone (ground truth: no torso), as a camera that sees the empty
scene before someone walks in. Everything is drawn from random streams seeded by --seed: the same
arguments give the same bag, byte for byte.

Example:
  generate_camera_bag.py --motion walk_across --seed 1 --out /tmp/camera.bag
  generate_camera_bag.py --motion cross_two --seed 1 --frames 90 --out /tmp/cross.bag   # two people crossing
"""
import argparse
import json
import math
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from torso_eval import body, rosio, sequences  # noqa: E402
from torso_eval.motions import MOTIONS, SCENES  # noqa: E402

IMAGE_TOPIC = '/camera/image_raw'
# Grey level of each body part group (0..255): distinct, so the figure has internal edges like clothing.
PART_GREY = {'torso': 175, 'pelvis': 120, 'neck': 200, 'head': 205, 'arm_r': 150, 'arm_l': 140,
             'leg_r': 95, 'leg_l': 105}
# Scenes: which garment each part wears (head and neck stay skin/hair grey).
GARMENT = {'torso': 'shirt', 'arm_r': 'shirt', 'arm_l': 'shirt', 'pelvis': 'trousers', 'leg_r': 'trousers',
           'leg_l': 'trousers'}


def background_base(width, height, seed):
    """A static colour texture (float32 BGR, 0..255): blobs of colour at two scales and a few 'objects'."""
    rng = np.random.default_rng([seed, 1])
    img = np.zeros((height, width, 3), np.float32)
    for cells, amp in ((6, 50.0), (24, 25.0)):
        noise = rng.uniform(-1.0, 1.0, (max(2, height * cells // width), cells, 3)).astype(np.float32)
        img += amp * cv2.resize(noise, (width, height), interpolation=cv2.INTER_CUBIC)
    img += np.array([110.0, 125.0, 135.0], np.float32)
    for _ in range(5):                     # furniture: flat coloured rectangles with hard edges
        x, y = int(rng.integers(0, width - 20)), int(rng.integers(0, height - 20))
        w, h = int(rng.integers(15, width // 3)), int(rng.integers(15, height // 3))
        img[y:y + h, x:x + w] = rng.uniform(30, 230, 3)
    return np.clip(img, 0, 255)


def background(base, k, frames, seed):
    """The base texture under slowly changing light: a global gain of +-6 % and a warm patch drifting
    across the scene, both over the whole sequence."""
    h, w = base.shape[:2]
    rng = np.random.default_rng([seed, 2])
    phase = float(rng.uniform(0, 2 * math.pi))
    gain = 1.0 + 0.06 * math.sin(2 * math.pi * k / 400.0 + phase)
    cx = (0.2 + 0.6 * k / max(1, frames - 1)) * w
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    patch = np.exp(-(((xx - cx) / (0.3 * w)) ** 2 + ((yy - 0.3 * h) / (0.4 * h)) ** 2))
    warm = patch[:, :, None] * np.array([-4.0, 3.0, 10.0], np.float32)
    return base * gain + warm


def clothes(seed, person):
    """A scene person's garment colours: {'shirt': BGR factors, 'trousers': BGR factors} that multiply the
    parts' grey (0.35..1.35 a channel, drawn from the seed and the person)."""
    rng = np.random.default_rng([seed, 4, person])
    return {g: rng.uniform(0.35, 1.35, 3).astype(np.float32) for g in ('shirt', 'trousers')}


def figure_layers(pose, width, height, colours=None):
    """(image float32, alpha 0..1 float32, mask) of the figure: every part filled with its group's grey,
    edges anti-aliased. With `colours` (clothes()) the image is BGR, the garments tinted; else grey."""
    fig = body.Figure(pose, width, height)
    grey = np.zeros((height, width, 3) if colours else (height, width), np.float32)
    mask = np.zeros((height, width), np.uint8)
    for _, group, poly in fig.parts:
        part = body.fill(np.zeros_like(mask), poly)
        value = PART_GREY.get(group, 160)
        if colours:
            value = value * colours.get(GARMENT.get(group), np.ones(3, np.float32))
        grey[part > 0] = value
        mask |= part
    # Shading: a little lighter at the top, as under a ceiling light.
    rows = np.linspace(1.08, 0.92, height, dtype=np.float32)[:, None]
    grey *= rows[:, :, None] if colours else rows
    alpha = cv2.GaussianBlur(mask.astype(np.float32) / 255.0, (0, 0), 0.6)
    return grey, alpha, mask


def shadow_alpha(mask, strength=0.4):
    """The figure's shadow cast on the floor by a low light: the silhouette sheared sideways and
    flattened onto its feet row, soft-edged. Returns how much each pixel is darkened (0..strength)."""
    pts = cv2.findNonZero(mask)
    if pts is None:
        return np.zeros(mask.shape, np.float32)
    x, y, w, h = cv2.boundingRect(pts)
    feet = float(y + h - 1)
    # (x, y) -> (x + 0.7 (feet - y), feet - 0.25 (feet - y))
    m = np.float32([[1.0, -0.7, 0.7 * feet], [0.0, 0.25, 0.75 * feet]])
    cast = cv2.warpAffine(mask, m, (mask.shape[1], mask.shape[0]), flags=cv2.INTER_LINEAR)
    soft = cv2.GaussianBlur(cast.astype(np.float32) / 255.0, (0, 0), 1.5)
    return strength * soft


def render_frame(k, lead_in, spec, base, variation, noise_sigma, shadows):
    """(bgr8 image, truth dict) of frame k (lead-in frames first)."""
    w, h = spec.width, spec.height
    img = background(base, k, spec.frames + lead_in, spec.seed)
    i = k - lead_in
    if spec.motion in SCENES:
        return render_scene_frame(k, i, spec, img, noise_sigma, shadows)
    if i < 0:
        truth = {'figure_present': False, 'torso_present': False, 'torso_box': [0, 0, 0, 0],
                 'torso_polygon': [], 'torso_area': 0, 'visible_fraction': 0.0, 'parts': {}, 'dropped': False}
    else:
        pose = MOTIONS[spec.motion][0](i, spec.frames, variation)
        _, truth = body.render(pose, w, h)
        grey, alpha, mask = figure_layers(pose, w, h)
        if shadows:
            img = img * (1.0 - shadow_alpha(mask))[:, :, None]
        img = img * (1.0 - alpha[:, :, None]) + (grey * alpha)[:, :, None]
    truth['index'] = k
    truth['stamp_ns'] = sequences.stamp_ns(k)
    rng = np.random.default_rng([spec.seed, k, 3])
    img = img + rng.normal(0.0, noise_sigma, img.shape).astype(np.float32)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8), truth


def render_scene_frame(k, i, spec, img, noise_sigma, shadows):
    """A scene's frame k (its i-th with people; lead-in when i < 0): every person in their clothes, further ones
    first, over the background `img`. Truth: person 1's at the top level, 'persons' every person's (ids 1..n)."""
    people = []
    if i >= 0:
        func, n = SCENES[spec.motion][0], SCENES[spec.motion][2]
        figures = func(i, spec.frames, [sequences.variation(spec.seed, p) for p in range(n)])
        _, people = body.render_scene(figures, spec.width, spec.height)
        for p, person in enumerate(people):
            person['id'] = p + 1
        for p in sorted(range(n), key=lambda q: -figures[q][1]):
            colour, alpha, mask = figure_layers(figures[p][0], spec.width, spec.height, clothes(spec.seed, p))
            if shadows:
                img = img * (1.0 - shadow_alpha(mask))[:, :, None]
            img = img * (1.0 - alpha[:, :, None]) + colour * alpha[:, :, None]
        truth = dict(people[0], persons=people)
    else:
        truth = {'figure_present': False, 'torso_present': False, 'torso_box': [0, 0, 0, 0], 'torso_polygon': [],
                 'torso_area': 0, 'visible_fraction': 0.0, 'parts': {}, 'dropped': False, 'persons': []}
    truth['index'] = k
    truth['stamp_ns'] = sequences.stamp_ns(k)
    rng = np.random.default_rng([spec.seed, k, 3])
    img = img + rng.normal(0.0, noise_sigma, img.shape).astype(np.float32)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8), truth


def bgr_msg(img, hdr):
    h, w = img.shape[:2]
    return rosio.Image(header=hdr, height=h, width=w, encoding='bgr8', is_bigendian=0, step=3 * w,
                       data=np.ascontiguousarray(img).tobytes())


def write_camera_bag(path, spec, lead_in=30, noise_sigma=3.0, shadows=True, compression='none', png_dir=None):
    """Writes the bag; returns the number of frames written."""
    rosio.require()
    import rosbag
    from std_msgs.msg import String
    base = background_base(spec.width, spec.height, spec.seed)
    variation = sequences.variation(spec.seed)
    info = {'name': spec.name, 'motion': spec.motion, 'seed': spec.seed, 'corrupt': 'camera',
            'lead_in': lead_in, 'noise_sigma': noise_sigma, 'shadows': shadows}
    total = lead_in + spec.frames
    if png_dir:
        os.makedirs(png_dir, exist_ok=True)
    with rosbag.Bag(path, 'w', compression=compression) as bag:
        for k in range(total):
            img, truth = render_frame(k, lead_in, spec, base, variation, noise_sigma, shadows)
            hdr = rosio.header(k, truth['stamp_ns'])
            if k == 0:
                bag.write(rosio.INFO_TOPIC, String(data=json.dumps(info, sort_keys=True)), hdr.stamp)
            bag.write(IMAGE_TOPIC, bgr_msg(img, hdr), hdr.stamp)
            bag.write(rosio.TRUTH_TOPIC, rosio.truth_msg(truth, hdr), hdr.stamp)
            if 'persons' in truth:
                bag.write(rosio.TRUTHS_TOPIC, rosio.truth_array_msg(truth, hdr), hdr.stamp)
            if png_dir:
                cv2.imwrite(os.path.join(png_dir, '%04d.png' % k), img)
    return total


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--motion', choices=sorted(MOTIONS) + sorted(SCENES), default='walk_across',
                   help='a motion of one figure, or a scene of several people (cross_two, three_people, meet_part)')
    p.add_argument('--frames', type=int, help='frames with the figure (default: the motion\'s own length)')
    p.add_argument('--lead-in', type=int, default=30, help='background-only frames first (default 30)')
    p.add_argument('--seed', type=int, default=1)
    p.add_argument('--width', type=int, default=320)
    p.add_argument('--height', type=int, default=240)
    p.add_argument('--noise', type=float, default=3.0, help='sensor noise sigma in grey levels (default 3)')
    p.add_argument('--no-shadow', action='store_true', help='no cast shadow')
    p.add_argument('--compression', choices=('none', 'bz2', 'lz4'), default='none')
    p.add_argument('--png-dir', help='also write every frame as a PNG here')
    p.add_argument('--out', required=True, help='output bag')
    a = p.parse_args(argv)
    frames = a.frames if a.frames is not None else {**MOTIONS, **SCENES}[a.motion][1]
    if frames < 1 or a.lead_in < 0:
        p.error('--frames must be positive and --lead-in not negative')
    if a.width < 16 or a.height < 16:
        p.error('--width and --height must be at least 16')
    if a.noise < 0:
        p.error('--noise must not be negative')
    name = os.path.splitext(os.path.basename(a.out))[0]
    spec = sequences.SequenceSpec(name, a.motion, frames, a.seed, 'none', a.width, a.height)
    n = write_camera_bag(a.out, spec, a.lead_in, a.noise, not a.no_shadow, a.compression, a.png_dir)
    print('%s: %d frames (%d lead-in, %d with the figure), %dx%d bgr8 on %s' %
          (a.out, n, a.lead_in, frames, a.width, a.height, IMAGE_TOPIC))
    return 0


if __name__ == '__main__':
    sys.exit(main())
