#!/usr/bin/python3
"""rostest: camera_pipeline.launch (silhouette -> torso_tracker in one manager) on a generated camera bag.

Checks one /torso per camera frame with the frame's header, and, once the background model has warmed
up, the mean torso-box IoU with /torso_ground_truth over the frames whose torso is visible. With
~min_id_share (scenes of several people), also each person's id share on /torsos: the share of the frames
its torso is half visible (from the 5th) whose best-matching entry (IoU >= 0.3) is on its most frequent id."""
import collections
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rosbag
import rospkg
import rospy
import rostest
from torso_tracker.msg import TorsoArray, TorsoStamped

PKG = 'torso_tracker'
SCRIPTS = os.path.join(rospkg.RosPack().get_path(PKG), 'scripts')
sys.path.insert(0, SCRIPTS)
from torso_eval import metrics  # noqa: E402

LEAD_IN = 30          # background-only frames at the start of the bag
WARM_UP = 5           # frames with the figure that are not scored (the model still settles)


def box(roi):
    return (roi.x_offset, roi.y_offset, roi.width, roi.height)


class CameraPipeline(unittest.TestCase):
    def setUp(self):
        self.received = []
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber('/torso', TorsoStamped, self._on_torso, queue_size=1000)
        self.arrays = {}
        self.sub_all = rospy.Subscriber('/torsos', TorsoArray, self._on_torsos, queue_size=1000)
        self.tmp = tempfile.mkdtemp(prefix='torso_tracker_camera_')

    def tearDown(self):
        self.sub.unregister()
        self.sub_all.unregister()

    def _on_torsos(self, msg):
        with self.lock:
            self.arrays[msg.header.stamp.to_nsec()] = [(t.track_id, box(t.box)) for t in msg.torsos]

    def _id_shares(self, path):
        # As scripts/evaluate_camera's score_people, matched by stamp (a live run renumbers nothing else).
        with rosbag.Bag(path) as bag:
            truths = [m for _, m, _ in bag.read_messages(topics=['/torsos_ground_truth'])]
        per = collections.defaultdict(list)
        for m in truths:
            for t in m.torsos:
                if t.box.width > 0 and t.confidence >= 0.5:
                    per[t.track_id].append((m.header.stamp.to_nsec(), box(t.box)))
        with self.lock:
            arrays = dict(self.arrays)
        shares = {}
        for person, frames in per.items():
            ids = []
            for stamp, want in frames[5:]:
                scored = [(metrics.iou(b, want), tid) for tid, b in arrays.get(stamp, []) if not metrics.is_empty(b)]
                best = max(scored, default=(0.0, None))
                ids.append(best[1] if best[0] >= 0.3 else None)
            counted = collections.Counter(t for t in ids if t is not None)
            shares[person] = counted.most_common(1)[0][1] / len(ids) if counted and ids else 0.0
        return shares

    def _on_torso(self, msg):
        with self.lock:
            self.received.append(msg)

    def _wait_for_subscription(self, topic, timeout=30.0):
        # Both nodelets are lazy: our /torso subscriber makes the tracker subscribe /silhouette, which
        # makes the silhouette nodelet subscribe the camera.
        master = rospy.get_master()
        deadline = time.time() + timeout
        while time.time() < deadline:
            _, _, state = master.getSystemState()
            if any(t == topic and s for t, s in state[1]):
                return True
            time.sleep(0.1)
        return False

    def test_one_torso_per_camera_frame_and_mean_torso_iou_above_the_floor(self):
        motion = rospy.get_param('~motion', 'walk_across')
        seed = int(rospy.get_param('~seed', 1))
        frames = int(rospy.get_param('~frames', 60))
        floor = float(rospy.get_param('~min_mean_iou', 0.6))
        path = os.path.join(self.tmp, 'camera.bag')
        subprocess.run([sys.executable, os.path.join(SCRIPTS, 'generate_camera_bag.py'), '--motion', motion,
                        '--seed', str(seed), '--frames', str(frames), '--lead-in', str(LEAD_IN), '--out', path],
                       check=True, stdin=subprocess.DEVNULL, timeout=200)
        with rosbag.Bag(path) as bag:
            truth = [m for _, m, _ in bag.read_messages(topics=['/torso_ground_truth'])]
            headers = [m.header for _, m, _ in bag.read_messages(topics=['/camera/image_raw'])]
        self.assertEqual(len(truth), LEAD_IN + frames)

        self.assertTrue(self._wait_for_subscription('/camera/image_raw'), 'nobody subscribed the camera topic')
        subprocess.run(['rosbag', 'play', '-q', '--wait-for-subscribers', path, '--topics', '/camera/image_raw'],
                       check=True, stdin=subprocess.DEVNULL, timeout=120)
        deadline = time.time() + 60.0
        while time.time() < deadline:
            with self.lock:
                if len(self.received) >= len(headers):
                    break
            time.sleep(0.1)
        time.sleep(0.5)  # anything extra would arrive now
        with self.lock:
            got = list(self.received)
        self.assertEqual(len(got), len(headers), 'expected one /torso per camera frame')
        for want, msg in zip(headers, got):
            self.assertEqual(msg.header.stamp, want.stamp)
            self.assertEqual(msg.header.frame_id, want.frame_id)

        ious, absent_ok = [], []
        for k, (t, msg) in enumerate(zip(truth, got)):
            rec = metrics.frame_record(box(t.box), t.confidence, box(msg.box), msg.confidence)
            if k < LEAD_IN:
                absent_ok.append(rec['absent_ok'])
            elif k >= LEAD_IN + WARM_UP and rec['class'] == 'visible':
                ious.append(rec['iou'])
        self.assertGreater(len(ious), frames // 2, 'too few scored frames')
        mean = sum(ious) / len(ious)
        success = sum(i >= metrics.SUCCESS_IOU for i in ious) / len(ious)
        rospy.loginfo('camera pipeline %s seed %d: mean torso IoU %.3f over %d frames, success %.3f, '
                      'empty scene answered right %.3f', motion, seed, mean, len(ious), success,
                      sum(absent_ok) / max(1, len(absent_ok)))
        sys.stdout.write('\nRESULT motion=%s seed=%d frames=%d mean_iou=%.3f success=%.3f absent_ok=%.3f\n'
                         % (motion, seed, len(ious), mean, success, sum(absent_ok) / max(1, len(absent_ok))))
        # The empty scene before the figure walks in must not produce a confident torso.
        self.assertGreaterEqual(sum(absent_ok) / len(absent_ok), 0.9)
        self.assertGreaterEqual(mean, floor)
        min_share = float(rospy.get_param('~min_id_share', -1.0))
        if min_share >= 0.0:
            shares = self._id_shares(path)
            self.assertTrue(shares, 'no person in /torsos_ground_truth (not a scene bag?)')
            sys.stdout.write('RESULT id shares %s\n' % ', '.join('%d: %.3f' % kv for kv in sorted(shares.items())))
            mean_share = sum(shares.values()) / len(shares)
            self.assertGreaterEqual(mean_share, min_share, 'id shares %s' % shares)


if __name__ == '__main__':
    rospy.init_node('camera_pipeline_test')
    rostest.rosrun(PKG, 'camera_pipeline', CameraPipeline, sys.argv)
