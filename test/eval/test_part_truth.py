"""The per-pixel part ground truth of the generator (body.label_image, sequences.labelled_frames)."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts'))
from torso_eval import body, sequences  # noqa: E402
from torso_eval.body import (ARM_L, ARM_R, HEAD, LEG_L, LEG_R, NOISE, PELVIS, TORSO, Figure, Pose,  # noqa: E402
                             fill, render)
from torso_eval.motions import MOTIONS, SCENES  # noqa: E402

import numpy as np  # noqa: E402

W, H = 320, 240


def labels(pose):
    return render(pose, W, H, labels=True)


def run(motion, n, seed, spec='none', w=160, h=120):
    return list(sequences.labelled_frames(sequences.SequenceSpec('t', motion, n, seed, spec, w, h)))


def polygon_mask(poly):
    return fill(np.zeros((H, W), np.uint8), poly) > 0


class FigureLabels(unittest.TestCase):
    def test_white_pixels_are_exactly_labelled(self):
        for motion in MOTIONS:
            for _, sil, _, lab in run(motion, 10, 4):
                self.assertTrue(np.array_equal(lab['parts'] > 0, sil > 0), motion)
                self.assertLessEqual(set(np.unique(lab['parts'])), set(range(1, 8)) | {0}, motion)
                self.assertIsNone(lab['persons'])

    def test_same_output_with_and_without_labels(self):
        for motion, spec in (('dance', 'standard'), ('three_people', 'standard'), ('genie', 'none')):
            plain = list(sequences.frames(sequences.SequenceSpec('t', motion, 12, 5, spec, 160, 120)))
            for (i, s1, t1), (j, s2, t2, _) in zip(plain, run(motion, 12, 5, spec)):
                self.assertEqual((i, t1), (j, t2))
                self.assertTrue(np.array_equal(s1, s2))

    def test_rest_pose_regions(self):
        pose = Pose(ground=0.95, height=0.85)
        sil, truth, lab = labels(pose)
        fig = Figure(pose, W, H)
        torso = polygon_mask(fig.torso_polygon)
        # Nothing stands in front of the torso of the rest pose (the arms hang beside it, and where
        # the shoulder ends of the upper arms overlap it the torso's surface is nearer): all torso.
        self.assertTrue((lab[torso] == TORSO).all())
        # The pelvis is what of its capsule (the hip line +- PELVIS_R) lies outside the torso polygon,
        # whose bottom edge is the hip line: mostly below it, beside the narrow waist above it.
        ys = np.nonzero(lab == PELVIS)[0]
        hip, r = np.nonzero(torso)[0].max(), body.PELVIS_R * fig.scale
        self.assertGreater(len(ys), 50)
        self.assertGreaterEqual(ys.min(), hip - r - 1)
        self.assertLessEqual(ys.max(), hip + r + 1)
        self.assertGreater((ys > hip).sum(), 2 * (ys <= hip).sum())
        head_ys = np.nonzero(lab == HEAD)[0]
        self.assertLess(head_ys.max(), np.nonzero(torso)[0].min() + 1)       # head and neck above the torso
        self.assertEqual(head_ys.min(), np.nonzero(sil)[0].min())             # up to the crown
        # Body x grows to the figure's right and the camera sees it from the front at yaw 0 (the
        # generator's convention): arm_r and leg_r on the right of the image.
        for right, left in ((ARM_R, ARM_L), (LEG_R, LEG_L)):
            self.assertGreater(np.nonzero(lab == right)[1].mean(), np.nonzero(lab == left)[1].mean())
        # Every part's pixels lie inside that part's own polygons.
        for group, value in body.PART_VALUES.items():
            own = np.zeros((H, W), bool)
            for _, g, poly in fig.parts:
                if body.PART_VALUES[g] == value:
                    own |= polygon_mask(poly)
            self.assertFalse(((lab == value) & ~own).any(), group)

    def test_forearm_in_front_of_the_chest(self):
        # Both arms raised forward and swung inwards, elbows bent: the forearms cross the chest.
        crossed = Pose(ground=0.95, height=0.85, arms={'r': (70, -40, 60), 'l': (70, -40, 60)})
        _, truth, lab = labels(crossed)
        fig = Figure(crossed, W, H)
        forearm = polygon_mask([p for n, _, p in fig.parts if n == 'arm_r_lower'][0])
        torso = polygon_mask(fig.torso_polygon)
        both = forearm & torso
        self.assertGreater(both.sum(), 30)
        self.assertTrue(np.isin(lab[both], (ARM_L, ARM_R)).all())
        self.assertLess(truth['visible_fraction'], 0.9)
        # The same arms swung behind the back (flexion backwards): the torso is in front.
        behind = Pose(ground=0.95, height=0.85, arms={'r': (-40, -25, 30), 'l': (-40, -25, 30)})
        _, _, lab = labels(behind)
        fig = Figure(behind, W, H)
        torso = polygon_mask(fig.torso_polygon)
        self.assertTrue((lab[torso] == TORSO).all())

    def test_profile_near_arm_covers_the_torso(self):
        # yaw 90 faces image right: body -x (arm_l) is towards the camera, arm_r behind the torso.
        for yaw, near, far in ((90, ARM_L, ARM_R), (-90, ARM_R, ARM_L)):
            _, _, lab = labels(Pose(ground=0.95, height=0.85, yaw=yaw))
            self.assertGreater((lab == near).sum(), 2.5 * max(1, (lab == far).sum()), yaw)

    def test_front_most_point_not_centre(self):
        # A forward pitch moves the shoulder (high on the spine) in front of the torso's centre, so by
        # the depth of their centres the hanging upper arm would cover the chest at the shoulder; the
        # torso's surface is nearer there, and the label says so.
        pitch = 15
        r = body._rx(pitch)
        shoulder = r @ np.array([body.SHOULDER_X, body.SHOULDER_U * body.TORSO_LEN, 0])
        elbow = shoulder + body.UPPER_ARM * (r @ body._rz(10) @ body.DOWN)      # default arm: abduction 10
        self.assertGreater((shoulder + elbow)[2] / 2, (r @ body.UP)[2] * body.TORSO_LEN / 2)
        pose = Pose(ground=0.95, height=0.85, torso_pitch=pitch)
        fig = Figure(pose, W, H)
        arm_k = [k for k, (n, _, _) in enumerate(fig.parts) if n == 'arm_r_upper'][0]
        self.assertGreater(fig.fronts[0], fig.fronts[arm_k])                  # parts[0] is the torso
        _, _, lab = labels(pose)
        overlap = polygon_mask(fig.parts[arm_k][2]) & polygon_mask(fig.torso_polygon)
        self.assertGreater(overlap.sum(), 10)
        self.assertTrue((lab[overlap] == TORSO).all())

    def test_corruption_noise_and_removed_pixels(self):
        clean = run('walk_across', 20, 7)
        noisy = run('walk_across', 20, 7, 'ragged:1.5,holes:3,blobs:3,bars:2,salt:0.01,drop:0.2')
        saw_noise = saw_removed = saw_drop = False
        for (_, csil, _, clab), (_, sil, t, lab) in zip(clean, noisy):
            parts = lab['parts']
            self.assertTrue(np.array_equal(parts > 0, sil > 0))
            if t['dropped']:
                self.assertEqual(parts.max(), 0)
                saw_drop = True
                continue
            body_px = (sil > 0) & (csil > 0)
            self.assertTrue(np.array_equal(parts[body_px], clab['parts'][body_px]))   # the figure keeps its parts
            added = (sil > 0) & (csil == 0)
            self.assertTrue((parts[added] == NOISE).all())
            self.assertTrue(np.array_equal(parts == NOISE, added))
            saw_noise |= added.any()
            saw_removed |= ((csil > 0) & (sil == 0)).any()
        self.assertTrue(saw_noise and saw_removed and saw_drop)


class SceneLabels(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.n = 40
        cls.frames = run('cross_two', cls.n, 107)

    def test_persons_image(self):
        func = SCENES['cross_two'][0]
        vs = [sequences.variation(107, k) for k in range(2)]
        overlap_seen = False
        for i, sil, t, lab in self.frames:
            people, parts = lab['persons'], lab['parts']
            self.assertTrue(np.array_equal(people > 0, sil > 0))
            self.assertTrue(np.array_equal(parts > 0, sil > 0))
            (p1, d1), (p2, d2) = func(i, self.n, vs)
            self.assertLess(d1, d2)                           # person 1 is in front
            s1, _, l1 = render(p1, 160, 120, labels=True)
            s2, _, l2 = render(p2, 160, 120, labels=True)
            # the front figure wins: all its pixels are person 1 with its own part labels
            self.assertTrue((people[s1 > 0] == 1).all())
            self.assertTrue(np.array_equal(parts[s1 > 0], l1[s1 > 0]))
            back = (s2 > 0) & (s1 == 0)
            self.assertTrue((people[back] == 2).all())
            self.assertTrue(np.array_equal(parts[back], l2[back]))
            overlap_seen |= ((s1 > 0) & (s2 > 0)).any()
        self.assertTrue(overlap_seen)

    def test_corrupted_scene(self):
        for _, sil, t, lab in run('three_people', 15, 208, 'standard'):
            self.assertTrue(np.array_equal(lab['parts'] > 0, sil > 0))
            # noise belongs to nobody; every figure pixel to someone
            self.assertTrue(np.array_equal(lab['persons'] == 0, (lab['parts'] == NOISE) | (sil == 0)))
            self.assertLessEqual(set(np.unique(lab['persons'])), {0, 1, 2, 3})


if __name__ == '__main__':
    unittest.main()
