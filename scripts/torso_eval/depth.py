"""Depth images of the generator's figures in a room (floor + back wall), with a depth-sensor model.

The figure keeps its 2-D rendering (body.Figure, weak perspective): a person of height H_m metres whose
pelvis is Z metres from a pinhole camera (focal f px, at CAMERA_HEIGHT above the floor, looking level) is
drawn f * H_m / Z pixels tall with the feet on the floor's image row at Z. Each body part gets a depth
surface: its front-most point (Figure.fronts) on its medial axis, receding towards its outline like a
cylinder of the part's half-thickness. The sensor model (structured light, Kinect-like): axial noise
sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m (Nguyen et al. 2012), quantisation in 1/8 px disparity steps
(step ~ z^2 / (8 f b): 7 cm at 5 m), holes at depth edges, surfaces without returns (a window in the
back wall, hair), range 0.5-8 m. Images are 16UC1 millimetres; 0 = no return.

Ground truth: the torso centre in 3-D (metres, optical frame: x right, y down, z forward) is the
midpoint of pelvis and neck base on the torso's axis, deprojected from its pixel at its depth.
"""
import math
from dataclasses import dataclass

import cv2
import numpy as np

from . import body
from .motions import MOTIONS
from .sequences import stamp_ns, variation

CAMERA_HEIGHT = 0.9          # m above the floor, optical axis level
FOCAL_PER_WIDTH = 200.0 / 320.0   # f = 200 px at 320x240 (62 degrees vertical field, like RGB-D cameras)
FB = 580.0 * 0.075           # focal [px] x baseline [m] of the structured-light sensor's disparity
SUBPIXEL = 8.0               # disparity steps per pixel
MIN_RANGE, MAX_RANGE = 0.5, 8.0
EDGE_JUMP = 0.15             # m: a depth step this large between neighbours makes an edge
EDGE_DROP = 0.5              # probability that an edge pixel has no return
HAIR_DROP = 0.7              # probability that a pixel of the top third of the head has no return
SPECKLE_DROP = 0.003         # probability of a random missing return
DEPTH_MOTIONS = ('walk_across', 'hop_turn', 'squat', 'genie', 'tharp', 'walk_across', 'dance')


@dataclass
class DepthSpec:
    name: str
    motion: str
    frames: int
    seed: int
    width: int = 320
    height: int = 240
    near: float = 1.5        # m: the pelvis distance range of the sequence (start and end drawn in it)
    far: float = 5.0
    lead_in: int = 45        # frames of the empty room first (1.5 s: the background is learnt in 40)


def intrinsics(width, height):
    f = FOCAL_PER_WIDTH * width
    return f, f, (width - 1) / 2.0, (height - 1) / 2.0


def camera_info_dict(width, height):
    fx, fy, cx, cy = intrinsics(width, height)
    return {'width': width, 'height': height, 'K': [fx, 0, cx, 0, fy, cy, 0, 0, 1],
            'P': [fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0], 'D': [0.0] * 5, 'distortion_model': 'plumb_bob'}


def sequence_variation(spec):
    """Person height, distances at start and end, wall distance: fixed by the seed."""
    rng = np.random.default_rng([spec.seed, 4243])
    z0, z1 = rng.uniform(spec.near, spec.far, 2)
    return {'person_height': float(rng.uniform(1.6, 1.8)), 'z0': float(z0), 'z1': float(z1),
            'wall': float(rng.uniform(6.0, 7.0)), 'window_x': float(rng.uniform(0.1, 0.7))}


def room_depth(width, height, wall):
    """True depth [m] of floor and back wall per pixel."""
    fx, fy, cx, cy = intrinsics(width, height)
    v = np.arange(height, dtype=np.float64)[:, None] - cy
    with np.errstate(divide='ignore'):
        floor = np.where(v > 0, fy * CAMERA_HEIGHT / np.maximum(v, 1e-9), np.inf)
    return np.broadcast_to(np.minimum(floor, wall), (height, width)).astype(np.float64).copy()


def place(pose, z, person_height, width, height):
    """The pose scaled and grounded for a pelvis at z metres."""
    fx, fy, cx, cy = intrinsics(width, height)
    pose.height = fy * person_height / z / height
    pose.ground = (cy + fy * CAMERA_HEIGHT / z) / height
    return pose


def _part_surface(poly, width, height):
    """(roi, mask patch, distance to the outline [px]) of one part, or None off the image."""
    x0, y0 = np.floor(poly.min(0)).astype(int) - 1
    x1, y1 = np.ceil(poly.max(0)).astype(int) + 2
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, width), min(y1, height)
    if x1 <= x0 or y1 <= y0:
        return None
    mask = body.fill(np.zeros((y1 - y0, x1 - x0), np.uint8), poly - [x0, y0])
    if not mask.any():
        return None
    return (x0, y0, x1, y1), mask > 0, cv2.distanceTransform(mask, cv2.DIST_L2, 3)


def _bulge(dist, front_depth, half_thickness_m):
    """front_depth on the medial axis, receding by up to half_thickness_m towards the outline."""
    rho = 1.0 - dist / max(float(dist.max()), 1e-6)
    return front_depth + half_thickness_m * (1.0 - np.sqrt(np.clip(1.0 - rho ** 2, 0.0, 1.0)))


def torso_centre(fig, pose, z, person_height, width, height):
    """Ground truth: the torso's 3-D centre [m] (optical frame) and its pixel."""
    t = fig.torso_polygon
    k = len(body.TORSO_LEVELS)
    pelvis_px, neck_px = (t[0] + t[-1]) / 2.0, (t[k - 1] + t[k]) / 2.0
    px = (pelvis_px + neck_px) / 2.0
    r_torso = body._rz(-pose.torso_lean) @ body._rx(pose.torso_pitch)
    mid = 0.5 * body.TORSO_LEN * (r_torso @ body.UP)
    zc = z - fig._z(mid) * person_height
    fx, fy, cx, cy = intrinsics(width, height)
    return [float((px[0] - cx) * zc / fx), float((px[1] - cy) * zc / fy), float(zc)], [float(px[0]), float(px[1])]


def torso_half_thickness(fig):
    """How far the torso's front lies before its axis along the view [units of H]: the support of its
    middle cross-section (half-width 0.1, half-depth 0.06) in the camera direction after the yaw."""
    pose = fig.pose
    r_torso = body._rz(-pose.torso_lean) @ body._rx(pose.torso_pitch)
    lat_z, dep_z = fig._z(r_torso @ np.array([1.0, 0, 0])), fig._z(r_torso @ body.FORWARD)
    return math.hypot(0.1 * lat_z, 0.06 * dep_z)


def figure_depth(fig, z, person_height, width, height):
    """True depth [m] of the figure (inf where it is not) and its head's top-third mask."""
    fx = intrinsics(width, height)[0]
    depth = np.full((height, width), np.inf)
    hair = np.zeros((height, width), bool)
    for k in range(len(fig.parts)):
        name, group, poly = fig.parts[k]
        front = z - fig.fronts[k] * person_height
        if group == 'torso':
            half = torso_half_thickness(fig) * person_height
        elif group == 'head':
            half = body.HEAD_HALF_D * person_height
        else:
            half = None
        surf = _part_surface(poly, width, height)
        if surf is None:
            continue
        (x0, y0, x1, y1), mask, dist = surf
        if half is None:  # a limb: a cylinder as thick as it is wide
            half = float(dist.max()) * z / fx
        d = _bulge(dist, front, half)
        view = depth[y0:y1, x0:x1]
        np.copyto(view, np.minimum(view, np.where(mask, d, np.inf)))
        if group == 'head':
            top = poly[:, 1].min()
            rows = np.arange(y0, y1)[:, None]
            hair[y0:y1, x0:x1] |= mask & (rows < top + (poly[:, 1].max() - top) / 3.0)
    return depth, hair


def sensor(true_depth, hair, window, rng):
    """The sensor model on a true depth image [m]: uint16 millimetres, 0 = no return."""
    z = true_depth.copy()
    finite = np.isfinite(z)
    z[~finite] = 0.0
    sigma = 0.0012 + 0.0019 * (z - 0.4) ** 2
    z = z + rng.standard_normal(z.shape) * sigma
    with np.errstate(divide='ignore', invalid='ignore'):
        disparity = np.round(SUBPIXEL * FB / z) / SUBPIXEL       # quantisation in disparity: step ~ z^2
        zq = np.where(disparity > 0, FB / disparity, 0.0)
    t = np.where(finite, true_depth, 0.0).astype(np.float32)
    jump = cv2.dilate(t, np.ones((3, 3), np.uint8)) - cv2.erode(t, np.ones((3, 3), np.uint8))
    edge = jump > EDGE_JUMP
    lost = (edge & (rng.random(z.shape) < EDGE_DROP)) | (hair & (rng.random(z.shape) < HAIR_DROP))
    lost |= rng.random(z.shape) < SPECKLE_DROP
    lost |= window | ~finite | (zq < MIN_RANGE) | (zq > MAX_RANGE)
    out = np.round(zq * 1000.0)
    out[lost] = 0
    return np.clip(out, 0, 65535).astype(np.uint16)


def _empty_truth():
    return {'figure_present': False, 'torso_present': False, 'torso_box': [0, 0, 0, 0], 'torso_polygon': [],
            'torso_area': 0, 'visible_fraction': 0.0, 'parts': {}, 'dropped': False, 'torso_centre_3d': None,
            'torso_centre_px': None, 'distance': None}


def frames(spec):
    """Yield (index, depth uint16 mm, perfect silhouette uint8, truth dict) per frame: spec.lead_in frames of
    the empty room (the camera sees the room before the person comes), then spec.frames of the motion.
    truth: as body.render() makes it plus 'torso_centre_3d' [m], 'torso_centre_px', 'distance' (pelvis z
    [m]), 'stamp_ns' and 'index'."""
    func, v = MOTIONS[spec.motion][0], variation(spec.seed)
    dv = sequence_variation(spec)
    room = room_depth(spec.width, spec.height, dv['wall'])
    window = np.zeros((spec.height, spec.width), bool)
    wx = int(dv['window_x'] * spec.width)
    window[int(0.05 * spec.height):int(0.3 * spec.height), wx:wx + int(0.25 * spec.width)] = True
    rng = np.random.default_rng([spec.seed, 90210])
    for i in range(spec.lead_in + spec.frames):
        k = i - spec.lead_in
        if k < 0:
            depth = sensor(room, np.zeros(room.shape, bool), window, rng)
            truth = _empty_truth()
            truth.update(index=i, stamp_ns=stamp_ns(i))
            yield i, depth, np.zeros(room.shape, np.uint8), truth
            continue
        z = dv['z0'] + (dv['z1'] - dv['z0']) * k / max(1, spec.frames - 1)
        pose = place(func(k, spec.frames, v), z, dv['person_height'], spec.width, spec.height)
        sil, truth = body.render(pose, spec.width, spec.height)
        fig = body.Figure(pose, spec.width, spec.height)
        fdepth, hair = figure_depth(fig, z, dv['person_height'], spec.width, spec.height)
        true_depth = np.minimum(room, fdepth)
        # The window: no return from the wall there, but the figure in front of it returns.
        win = window & ~np.isfinite(fdepth)
        depth = sensor(true_depth, hair, win, rng)
        centre, centre_px = torso_centre(fig, pose, z, dv['person_height'], spec.width, spec.height)
        truth.update(torso_centre_3d=centre, torso_centre_px=centre_px, distance=float(z), index=i,
                     stamp_ns=stamp_ns(i))
        yield i, depth, sil, truth


def depth_set(seeds, frames_per_sequence=90, width=320, height=240):
    """One sequence per seed, the motion cycling through DEPTH_MOTIONS."""
    return [DepthSpec('depth_%s_%d' % (DEPTH_MOTIONS[s % len(DEPTH_MOTIONS)], s),
                      DEPTH_MOTIONS[s % len(DEPTH_MOTIONS)], frames_per_sequence, s, width, height)
            for s in seeds]


TRAINING_SEEDS = tuple(range(1, 11))
HELD_OUT_SEEDS = tuple(range(1000, 1014))
