"""An articulated human figure rendered as a binary silhouette, with per-part ground truth.

Body coordinates: x to the figure's right, y up, z forward (towards the camera at yaw 0), in units of
the standing body height H (sole to crown). Limbs are tapered cylinders, so their projected outline does
not depend on the view; torso and head are elliptic in cross-section, so they narrow in profile. The
figure is rotated by yaw about the vertical, projected orthographically, rolled in the image plane,
scaled to pixels and placed. Proportions follow the usual anthropometric fractions of stature
(Drillis & Contini): ankle 0.039, knee 0.285, hip joint 0.53, neck base 0.82, chin 0.87, crown 1.0.
"""
import math
from dataclasses import dataclass, field

import cv2
import numpy as np

# Lengths and radii in units of H.
TORSO_LEN = 0.29                         # hip-joint line to neck base
NECK_LEN = 0.05
NECK_R = 0.03
HEAD_HALF_H, HEAD_HALF_W, HEAD_HALF_D = 0.065, 0.05, 0.06
SHOULDER_X, SHOULDER_U = 0.105, 0.92     # shoulder joint: lateral offset, height as a fraction of TORSO_LEN
HIP_X = 0.05
PELVIS_R = 0.055
UPPER_ARM, UPPER_ARM_R = 0.186, (0.03, 0.025)
LOWER_ARM, LOWER_ARM_R = 0.23, (0.024, 0.018)    # forearm and hand
THIGH, THIGH_R = 0.245, (0.048, 0.035)
SHANK, SHANK_R = 0.246, (0.034, 0.024)
FOOT_FWD, FOOT_BACK, FOOT_R = 0.12, 0.03, 0.02
ANKLE_HEIGHT = 0.039
# Torso cross-sections: (fraction of TORSO_LEN above the hip line, half-width, half-depth).
TORSO_LEVELS = ((0.0, 0.095, 0.06), (0.30, 0.08, 0.055), (0.65, 0.105, 0.065),
                (0.90, 0.125, 0.06), (1.0, 0.10, 0.05))
# The joint ends of upper arms and thighs overlap the torso in every pose; they do not count as
# covering it, so a figure standing with arms at its sides is close to fully visible.
OCCLUDER_START = 0.35

# Values of the part label image (render(..., labels=True)); the neck counts as head.
BACKGROUND, TORSO, PELVIS, HEAD, ARM_L, ARM_R, LEG_L, LEG_R, NOISE = range(9)
PART_VALUES = {'torso': TORSO, 'pelvis': PELVIS, 'head': HEAD, 'neck': HEAD, 'arm_l': ARM_L, 'arm_r': ARM_R,
               'leg_l': LEG_L, 'leg_r': LEG_R}
PART_NAMES = ('background', 'torso', 'pelvis', 'head', 'arm_l', 'arm_r', 'leg_l', 'leg_r', 'noise')


@dataclass
class Pose:
    """One frame of a motion. Angles in degrees; positions as fractions of the image size."""
    x: float = 0.5                 # pelvis centre, fraction of the image width
    y: float = 0.6                 # pelvis centre, fraction of the image height (unless ground is set)
    ground: float = None           # if set: the lowest point of the figure lands on this image row fraction
    height: float = 0.7            # standing body height, fraction of the image height
    yaw: float = 0.0               # 0 = facing the camera, 90 = facing image right
    roll: float = 0.0              # image-plane rotation about the pelvis, counter-clockwise
    torso_pitch: float = 0.0       # forward bend
    torso_lean: float = 0.0        # sideways bend, towards the figure's right
    head_pitch: float = 0.0
    # (flexion forward, abduction outward, elbow flexion) per arm, 'r' and 'l'
    arms: dict = field(default_factory=lambda: {'r': (0.0, 10.0, 10.0), 'l': (0.0, 10.0, 10.0)})
    # (hip flexion forward, abduction outward, knee flexion) per leg
    legs: dict = field(default_factory=lambda: {'r': (0.0, 3.0, 3.0), 'l': (0.0, 3.0, 3.0)})


def _rx(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rz(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


DOWN = np.array([0.0, -1.0, 0.0])
UP = np.array([0.0, 1.0, 0.0])
FORWARD = np.array([0.0, 0.0, 1.0])


def _capsule(p1, p2, r1, r2, n=14):
    """Outline of a tapered capsule between two 2-D points: hull of its two end circles."""
    a = np.linspace(0, 2 * math.pi, n, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a)], 1)
    pts = np.vstack([p1 + r1 * ring, p2 + r2 * ring]).astype(np.float32)
    return cv2.convexHull(pts)[:, 0, :].astype(np.float64)


def _ellipse(centre, half_w, half_h, up_dir, n=24):
    """Ellipse with half_h along the 2-D unit vector up_dir and half_w across it."""
    a = np.linspace(0, 2 * math.pi, n, endpoint=False)
    across = np.array([-up_dir[1], up_dir[0]])
    return centre + np.outer(np.cos(a) * half_w, across) + np.outer(np.sin(a) * half_h, up_dir)


class Figure:
    """The posed figure as 2-D outlines in pixels (x right, y down).

    parts: list of (name, group, polygon) with group in torso, pelvis, head, neck, arm_r, arm_l, leg_r,
    leg_l; occluders: polygons that count as covering the torso (see OCCLUDER_START); fronts: per part
    (same order) how near the camera its front-most point is (camera-facing z in units of H after the
    yaw, larger = nearer), which orders the parts for the label image.
    """

    def __init__(self, pose, width, height):
        self.pose, self.width, self.height = pose, width, height
        yaw = math.radians(pose.yaw)
        self._cy, self._sy = math.cos(yaw), math.sin(yaw)
        roll = math.radians(pose.roll)
        # Image y grows downwards, so a counter-clockwise roll on screen is a negative angle there.
        self._rot = np.array([[math.cos(roll), math.sin(roll)], [-math.sin(roll), math.cos(roll)]])
        self.scale = pose.height * height
        self.parts, self.occluders, self.fronts = [], [], []
        self._build()
        assert len(self.fronts) == len(self.parts)
        origin = np.array([pose.x * width, pose.y * height])
        if pose.ground is not None:
            lowest = max(p[:, 1].max() for _, _, p in self.parts)
            origin[1] = pose.ground * height - lowest
        self.parts = [(n, g, p + origin) for n, g, p in self.parts]
        self.occluders = [p + origin for p in self.occluders]
        self.torso_polygon = self.parts[0][2]

    def _proj(self, p3):
        """Body point (units of H) to pixels relative to the pelvis centre."""
        x = p3[0] * self._cy + p3[2] * self._sy
        return self._rot @ np.array([x, -p3[1]]) * self.scale

    def _proj_dir(self, d3):
        x = d3[0] * self._cy + d3[2] * self._sy
        return self._rot @ np.array([x, -d3[1]])

    def _z(self, p3):
        """Camera-facing z of a body point or direction after the yaw (towards the camera positive)."""
        return -p3[0] * self._sy + p3[2] * self._cy

    def _front_capsule(self, p, q, rp, rq):
        """Front-most z of a tapered capsule between the 3-D points p and q (radii in units of H)."""
        return max(self._z(p) + rp, self._z(q) + rq)

    def _limb(self, group, root, rot_upper, rot_lower, lengths, radii, foot=False):
        (l1, l2), (ra, rb) = lengths, radii
        mid = root + l1 * (rot_upper @ DOWN)
        end = mid + l2 * (rot_lower @ DOWN)
        p0, p1, p2 = self._proj(root), self._proj(mid), self._proj(end)
        s = self.scale
        self.parts.append((group + '_upper', group, _capsule(p0, p1, ra[0] * s, ra[1] * s)))
        self.fronts.append(self._front_capsule(root, mid, ra[0], ra[1]))
        self.parts.append((group + '_lower', group, _capsule(p1, p2, rb[0] * s, rb[1] * s)))
        self.fronts.append(self._front_capsule(mid, end, rb[0], rb[1]))
        # Occluders: the upper piece from OCCLUDER_START of its length, the lower piece whole.
        q0 = p0 + OCCLUDER_START * (p1 - p0)
        r0 = (ra[0] + OCCLUDER_START * (ra[1] - ra[0])) * s
        self.occluders.append(_capsule(q0, p1, r0, ra[1] * s))
        self.occluders.append(self.parts[-1][2])
        if foot:
            fwd = rot_lower @ FORWARD
            sole = end + (FOOT_R - ANKLE_HEIGHT) * (rot_lower @ UP)
            toe, heel = self._proj(sole + FOOT_FWD * fwd), self._proj(sole - FOOT_BACK * fwd)
            poly = _capsule(heel, toe, FOOT_R * s, FOOT_R * 0.8 * s)
            self.parts.append((group + '_foot', group, poly))
            self.fronts.append(self._front_capsule(sole - FOOT_BACK * fwd, sole + FOOT_FWD * fwd,
                                                   FOOT_R, FOOT_R * 0.8))
            self.occluders.append(poly)

    def _build(self):
        pose, s = self.pose, self.scale
        r_torso = _rz(-pose.torso_lean) @ _rx(pose.torso_pitch)
        spine = r_torso @ UP
        pelvis, neck_base = np.zeros(3), TORSO_LEN * spine
        # Torso outline: cross-sections along the projected spine, widened by the view of their ellipse.
        a2, b2 = self._proj(pelvis), self._proj(neck_base)
        axis = b2 - a2
        n = np.linalg.norm(axis)
        up2 = axis / n if n > 1e-9 else self._rot @ np.array([0.0, -1.0])
        normal = np.array([-up2[1], up2[0]])
        lat2, dep2 = self._proj_dir(r_torso @ np.array([1.0, 0, 0])), self._proj_dir(r_torso @ FORWARD)
        lat_n, dep_n = abs(lat2 @ normal), abs(dep2 @ normal)
        left, right = [], []
        for u, hw, hd in TORSO_LEVELS:
            c = a2 + u * axis
            half = math.hypot(hw * lat_n, hd * dep_n) * s
            left.append(c - half * normal)
            right.append(c + half * normal)
        torso = np.array(left + right[::-1])
        self.parts.append(('torso', 'torso', torso))   # first: __init__ relies on it
        # Its front: the nearest point of the elliptic cross-sections (semi-axes along the torso's
        # lateral and forward directions).
        lat_z, dep_z = self._z(r_torso @ np.array([1.0, 0, 0])), self._z(r_torso @ FORWARD)
        self.fronts.append(max(self._z(u * neck_base) + math.hypot(hw * lat_z, hd * dep_z)
                               for u, hw, hd in TORSO_LEVELS))
        hip_r, hip_l = np.array([HIP_X, 0, 0]), np.array([-HIP_X, 0, 0])
        self.parts.append(('pelvis', 'pelvis',
                           _capsule(self._proj(hip_l), self._proj(hip_r), PELVIS_R * s, PELVIS_R * s)))
        self.fronts.append(self._front_capsule(hip_l, hip_r, PELVIS_R, PELVIS_R))
        # Neck and head follow the spine, tilted by head_pitch.
        r_head = r_torso @ _rx(pose.head_pitch)
        neck_top = neck_base + NECK_LEN * (r_head @ UP)
        self.parts.append(('neck', 'neck', _capsule(b2, self._proj(neck_top), NECK_R * s, NECK_R * s)))
        self.fronts.append(self._front_capsule(neck_base, neck_top, NECK_R, NECK_R))
        head_c = neck_top + HEAD_HALF_H * (r_head @ UP)
        head_up2 = self._proj_dir(r_head @ UP)
        hn = np.linalg.norm(head_up2)
        head_up2 = head_up2 / hn if hn > 1e-9 else up2
        h_lat, h_dep = self._proj_dir(r_head @ np.array([1.0, 0, 0])), self._proj_dir(r_head @ FORWARD)
        across = np.array([-head_up2[1], head_up2[0]])
        half_w = math.hypot(HEAD_HALF_W * (h_lat @ across), HEAD_HALF_D * (h_dep @ across)) * s
        head = _ellipse(self._proj(head_c), half_w, HEAD_HALF_H * s, head_up2)
        self.parts.append(('head', 'head', head))
        # An ellipsoid's nearest point: its support in the camera direction.
        self.fronts.append(self._z(head_c) + math.sqrt(
            (HEAD_HALF_W * self._z(r_head @ np.array([1.0, 0, 0]))) ** 2 +
            (HEAD_HALF_H * self._z(r_head @ UP)) ** 2 + (HEAD_HALF_D * self._z(r_head @ FORWARD)) ** 2))
        self.occluders.append(head)
        for side, sign in (('r', 1.0), ('l', -1.0)):
            flex, abd, elbow = pose.arms[side]
            shoulder = r_torso @ np.array([sign * SHOULDER_X, SHOULDER_U * TORSO_LEN, 0.0])
            base = r_torso @ _rz(sign * abd)
            self._limb('arm_' + side, shoulder, base @ _rx(-flex), base @ _rx(-(flex + elbow)),
                       (UPPER_ARM, LOWER_ARM), (UPPER_ARM_R, LOWER_ARM_R))
            flex, abd, knee = pose.legs[side]
            base = _rz(sign * abd)
            self._limb('leg_' + side, np.array([sign * HIP_X, 0.0, 0.0]), base @ _rx(-flex),
                       base @ _rx(-(flex - knee)), (THIGH, SHANK), (THIGH_R, SHANK_R), foot=True)


def fill(mask, polygon, value=255):
    """Fill a float polygon with 1/16-pixel precision."""
    pts = np.round(np.asarray(polygon) * 16).astype(np.int32).reshape(-1, 1, 2)
    cv2.fillPoly(mask, [pts], value, lineType=cv2.LINE_8, shift=4)
    return mask


def box_of_mask(mask):
    """Bounding box (x, y, w, h) of the non-zero pixels; (0, 0, 0, 0) when there are none."""
    pts = cv2.findNonZero(mask)
    if pts is None:
        return (0, 0, 0, 0)
    return tuple(int(v) for v in cv2.boundingRect(pts))


def outline_of_mask(mask):
    """Largest outer contour of a mask as an (N, 2) float array, or None."""
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return None
    return max(contours, key=cv2.contourArea)[:, 0, :].astype(np.float64)


def polygon_area_px(polygon):
    """Pixel count of a filled polygon, wherever it lies (rendered on its own canvas)."""
    p = np.asarray(polygon, dtype=np.float64)
    lo = np.floor(p.min(0)) - 1
    size = np.ceil(p.max(0) - lo).astype(int) + 2
    canvas = np.zeros((size[1], size[0]), np.uint8)
    return int(cv2.countNonZero(fill(canvas, p - lo)))


GROUPS = ('head', 'arm_r', 'arm_l', 'leg_r', 'leg_l')


def label_image(fig):
    """uint8 image of the figure's visible parts (PART_VALUES): the parts filled far to near (by their
    front-most point, Figure.fronts), each with the same polygon and rasterisation as the silhouette, so
    its non-zero pixels are exactly the silhouette's."""
    img = np.zeros((fig.height, fig.width), np.uint8)
    for k in sorted(range(len(fig.parts)), key=lambda k: (fig.fronts[k], k)):
        _, group, poly = fig.parts[k]
        fill(img, poly, PART_VALUES[group])
    return img


def render(pose, width, height, cover=None, labels=False):
    """Silhouette (uint8 0/255) and the frame's ground truth dict (see docs/evaluation.md); with labels
    also the part label image (label_image()) as a third value.

    cover: optional mask of what stands in front of the figure (other figures); those pixels count as
    covering its torso, like its own limbs."""
    fig = Figure(pose, width, height)
    sil = np.zeros((height, width), np.uint8)
    for _, _, poly in fig.parts:
        fill(sil, poly)
    torso_mask = fill(np.zeros_like(sil), fig.torso_polygon)
    occ = np.zeros_like(sil)
    for poly in fig.occluders:
        fill(occ, poly)
    if cover is not None:
        occ = cv2.bitwise_or(occ, cover)
    torso_area = polygon_area_px(fig.torso_polygon)
    visible = cv2.countNonZero(cv2.bitwise_and(torso_mask, cv2.bitwise_not(occ)))
    parts = {}
    for group in GROUPS:
        m = np.zeros_like(sil)
        for _, g, poly in fig.parts:
            if g == group:
                fill(m, poly)
        box = box_of_mask(m)
        outline = outline_of_mask(m)
        parts[group] = {'box': list(box), 'polygon': [] if outline is None else outline.round(2).tolist()}
    torso_box = box_of_mask(torso_mask)
    truth = {
        'figure_present': bool(cv2.countNonZero(sil) > 0),
        'torso_present': torso_box[2] > 0,
        'torso_box': list(torso_box),
        'torso_polygon': fig.torso_polygon.round(2).tolist(),
        'torso_area': torso_area,
        'visible_fraction': round(visible / torso_area, 4) if torso_area else 0.0,
        'parts': parts,
        'dropped': False,
    }
    if labels:
        return sil, truth, label_image(fig)
    return sil, truth


def render_scene(figures, width, height, labels=False):
    """Several figures in one silhouette (their union; binary, so overlapping figures merge).

    figures: [(pose, depth), ...] in person order, smaller depth nearer the camera. Returns the
    silhouette and, in the same order, each figure's ground truth dict as render() makes it, plus
    'figure_box' (its own silhouette's box) and 'depth'. A figure's visible_fraction is also reduced
    by every figure in front of it. With labels also the part label image of the scene (every figure's
    label_image(), the front figure's where they overlap) and the person image (0 none, k + 1 the k-th
    figure, the front one where they overlap)."""
    order = sorted(range(len(figures)), key=lambda k: figures[k][1])
    front = np.zeros((height, width), np.uint8)      # union of the figures rendered so far
    truths = [None] * len(figures)
    parts, people = np.zeros_like(front), np.zeros_like(front)
    for k in order:
        pose, depth = figures[k]
        out = render(pose, width, height, cover=front, labels=labels)
        sil, truth = out[:2]
        truth.update(figure_box=list(box_of_mask(sil)), depth=depth)
        truths[k] = truth
        if labels:
            new = (out[2] > 0) & (front == 0)         # not covered by a figure in front
            parts[new] = out[2][new]
            people[new] = k + 1
        front = cv2.bitwise_or(front, sil)
    if labels:
        return front, truths, parts, people
    return front, truths


def reference_torso_fractions(width=320, height=240):
    """Where the torso box sits inside the figure's bounding box for the standing frontal rest pose:
    (top, bottom) as fractions of the figure's height and (left, right) of its width. The
    anthropometric baseline uses these, so it is derived from this body model, not tuned on data."""
    sil, truth = render(Pose(x=0.5, ground=0.95, height=0.85), width, height)
    fx, fy, fw, fh = box_of_mask(sil)
    tx, ty, tw, th = truth['torso_box']
    return ((ty - fy) / fh, (ty + th - fy) / fh, (tx - fx) / fw, (tx + tw - fx) / fw)
