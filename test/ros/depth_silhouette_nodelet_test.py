#!/usr/bin/python3
"""rostest: the depth silhouette nodelet (torso_tracker/depth_silhouette) fed directly by this test."""
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import Image

PKG = 'torso_tracker'
W, H = 80, 60
BOX = (20, 15, 30, 25)   # x, y, w, h of the person-sized region 1.5 m in front of the 4 m wall


def depth_image(encoding, stamp, with_box=False, frame_id='depth_optical'):
    z = np.full((H, W), 4.0, np.float32)
    z[0:5, :] = 0.0                           # no return: never foreground
    if with_box:
        x, y, w, h = BOX
        z[y:y + h, x:x + w] = 2.5
    if encoding == '16UC1':
        data, step = np.round(z * 1000).astype('<u2'), 2 * W
    elif encoding == '32FC1':
        data, step = z.astype('<f4'), 4 * W
    else:
        data, step = np.zeros((H, W, 3), np.uint8), 3 * W
    msg = Image(height=H, width=W, encoding=encoding, is_bigendian=0, step=step,
                data=np.ascontiguousarray(data).tobytes())
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    return msg


def box_iou(msg):
    sil = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.step)[:, :msg.width] > 0
    truth = np.zeros_like(sil)
    x, y, w, h = BOX
    truth[y:y + h, x:x + w] = True
    return (sil & truth).sum() / float((sil | truth).sum())


class DepthSilhouetteNodelet(unittest.TestCase):
    stamp = None

    @classmethod
    def setUpClass(cls):
        cls.pub = rospy.Publisher('/depth', Image, queue_size=100)
        cls.stamp = rospy.Time(1600000000)

    def setUp(self):
        self.received = []
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber('/silhouette', Image, self._on, queue_size=100)

    def tearDown(self):
        self.sub.unregister()

    def _on(self, msg):
        with self.lock:
            self.received.append(msg)

    def _depth_subscribed(self):
        _, _, state = rospy.get_master().getSystemState()
        return any(t == '/depth' and s for t, s in state[1])

    def _wait(self, cond, timeout=20.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if cond():
                return True
            time.sleep(0.05)
        return False

    def _next_stamp(self):
        DepthSilhouetteNodelet.stamp += rospy.Duration(0, 33000000)
        return DepthSilhouetteNodelet.stamp

    def _connected(self):
        # The nodelet is lazy: after the previous test's subscriber left it unsubscribes /depth, and the master and
        # this publisher may still show that old connection while it goes. Background frames until one comes back
        # prove the new one (they only add to the background the nodelet learns).
        deadline = time.time() + 20.0
        while time.time() < deadline:
            with self.lock:
                if self.received:
                    break
            self.pub.publish(depth_image('16UC1', self._next_stamp()))
            time.sleep(0.1)
        time.sleep(0.3)
        with self.lock:
            came = bool(self.received)
            self.received = []
        return came

    def _send(self, msgs, expected):
        self.assertTrue(self._wait(self._depth_subscribed), 'the nodelet never subscribed /depth')
        self._wait(lambda: self.pub.get_num_connections() > 0)
        self.assertTrue(self._connected(), 'no silhouette came back for a background frame')
        for m in msgs:
            self.pub.publish(m)
            time.sleep(0.01)
        self._wait(lambda: len(self.received) >= expected)
        time.sleep(0.3)
        with self.lock:
            return list(self.received)

    def test_both_encodings_give_the_person_region_with_the_header_copied(self):
        for encoding in ('16UC1', '32FC1'):
            frames = [depth_image(encoding, self._next_stamp()) for _ in range(8)]
            last = depth_image(encoding, self._next_stamp(), with_box=True, frame_id='depth_' + encoding)
            got = self._send(frames + [last], len(frames) + 1)
            self.assertEqual(len(got), len(frames) + 1, encoding)
            self.assertEqual(got[-1].header.stamp, last.header.stamp)
            self.assertEqual(got[-1].header.frame_id, 'depth_' + encoding)
            self.assertEqual(got[-1].encoding, 'mono8')
            self.assertGreater(box_iou(got[-1]), 0.9, encoding)

    def test_a_colour_image_is_dropped_and_the_nodelet_keeps_running(self):
        got = self._send([depth_image('rgb8', self._next_stamp()),
                          depth_image('16UC1', self._next_stamp())], 1)
        self.assertEqual(len(got), 1)
        self.assertEqual(got[0].encoding, 'mono8')


if __name__ == '__main__':
    rospy.init_node('depth_silhouette_nodelet_test')
    rostest.rosrun(PKG, 'depth_silhouette_nodelet', DepthSilhouetteNodelet)
