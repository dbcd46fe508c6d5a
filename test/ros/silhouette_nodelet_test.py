#!/usr/bin/python3
"""rostest: the silhouette nodelet (torso_tracker/silhouette) fed directly by this test."""
import sys
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from dynamic_reconfigure.client import Client
from sensor_msgs.msg import Image

PKG = 'torso_tracker'
W, H = 80, 60
BG = (90, 140, 60)          # flat BGR background
SQUARE = (20, 15, 30, 25)   # x, y, w, h of the bright object in the test frame


def image(encoding, stamp, with_square=False, frame_id='cam_frame'):
    bgr = np.zeros((H, W, 3), np.uint8)
    bgr[:] = BG
    if with_square:
        x, y, w, h = SQUARE
        bgr[y:y + h, x:x + w] = (250, 250, 250)
    if encoding == 'bgr8':
        data, step = bgr, 3 * W
    elif encoding == 'rgb8':
        data, step = bgr[:, :, ::-1], 3 * W
    elif encoding == 'mono8':
        data, step = (bgr.astype(np.float32) @ np.array([0.114, 0.587, 0.299])).astype(np.uint8), W
    else:
        raise ValueError(encoding)
    msg = Image(height=H, width=W, encoding=encoding, is_bigendian=0, step=step,
                data=np.ascontiguousarray(data).tobytes())
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    return msg


def square_iou(msg):
    sil = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.step)[:, :msg.width] > 0
    truth = np.zeros_like(sil)
    x, y, w, h = SQUARE
    truth[y:y + h, x:x + w] = True
    return (sil & truth).sum() / float((sil | truth).sum())


class SilhouetteNodelet(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pub = rospy.Publisher('/cam', Image, queue_size=100)
        cls.stamp = rospy.Time(1600000000)

    def setUp(self):
        self.received = []
        self.lock = threading.Lock()

    def _on(self, msg):
        with self.lock:
            self.received.append(msg)

    def _camera_subscribed(self):
        _, _, state = rospy.get_master().getSystemState()
        return any(t == '/cam' and s for t, s in state[1])

    def _wait(self, cond, timeout=20.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if cond():
                return True
            time.sleep(0.05)
        return False

    def _next_stamp(self):
        SilhouetteNodelet.stamp += rospy.Duration(0, 33000000)
        return SilhouetteNodelet.stamp

    def _send(self, msgs, expected):
        """Publishes msgs; waits until `expected` silhouettes arrived (and a little longer)."""
        with self.lock:
            self.received = []
        for m in msgs:
            self.pub.publish(m)
            time.sleep(0.01)
        self._wait(lambda: len(self.received) >= expected, 20.0)
        time.sleep(0.5)
        with self.lock:
            return list(self.received)

    def _subscribe(self):
        sub = rospy.Subscriber('/silhouette', Image, self._on, queue_size=100)
        self.assertTrue(self._wait(self._camera_subscribed), 'the nodelet did not subscribe /cam')
        # The master shows the subscription before our publisher has connected to it: send background
        # frames until one comes back, so no test frame is lost to connection set-up.
        with self.lock:
            self.received = []
        deadline = time.time() + 20.0
        while time.time() < deadline:
            self.pub.publish(image('bgr8', self._next_stamp()))
            if self._wait(lambda: len(self.received) > 0, 0.2):
                break
        self.assertTrue(self.received, 'no silhouette came back')
        time.sleep(0.3)
        return sub

    def test_1_lazy_subscribes_the_camera_only_while_silhouette_has_a_subscriber(self):
        time.sleep(1.0)
        self.assertFalse(self._camera_subscribed(), 'subscribed /cam with no output subscriber')
        sub = self._subscribe()
        sub.unregister()
        self.assertTrue(self._wait(lambda: not self._camera_subscribed()), 'did not unsubscribe /cam')

    def test_2_every_accepted_encoding_gives_a_mono8_silhouette_with_the_input_header(self):
        sub = self._subscribe()
        try:
            for enc in ('bgr8', 'rgb8', 'mono8'):
                msgs = [image(enc, self._next_stamp()) for _ in range(20)]
                msgs.append(image(enc, self._next_stamp(), with_square=True, frame_id='other_frame'))
                got = self._send(msgs, len(msgs))
                self.assertEqual(len(got), len(msgs), enc)
                for want, out in zip(msgs, got):
                    self.assertEqual(out.header.stamp, want.header.stamp)
                    self.assertEqual(out.header.frame_id, want.header.frame_id)
                    self.assertEqual((out.encoding, out.width, out.height), ('mono8', W, H))
                self.assertGreaterEqual(square_iou(got[-1]), 0.8, enc)
                values = set(np.frombuffer(got[-1].data, np.uint8).tolist())
                self.assertTrue(values <= {0, 255}, values)
        finally:
            sub.unregister()

    def test_3_unsupported_and_malformed_images_are_dropped_and_the_stream_goes_on(self):
        sub = self._subscribe()
        try:
            good = [image('bgr8', self._next_stamp()) for _ in range(3)]
            wrong = image('bgr8', self._next_stamp())
            wrong.encoding = '16UC1'
            short = image('bgr8', self._next_stamp())
            short.data = short.data[:100]
            narrow = image('bgr8', self._next_stamp())
            narrow.step = 10
            empty = image('mono8', self._next_stamp())
            empty.width = empty.height = 0
            empty.data = b''
            after = image('bgr8', self._next_stamp())
            got = self._send(good + [wrong, short, narrow, empty, after], 4)
            self.assertEqual([m.header.stamp for m in got], [m.header.stamp for m in good + [after]])
        finally:
            sub.unregister()

    def test_4_reconfigure_to_knn_is_accepted_and_still_finds_the_object(self):
        sub = self._subscribe()
        try:
            client = Client('/silhouette', timeout=10)
            # KNN builds its sample model only with the automatic rate (docs/camera_front_end.md).
            cfg = client.update_configuration({'method': 1, 'close_size': 5, 'learning_rate': -1.0})
            self.assertEqual((cfg['method'], cfg['close_size'], cfg['learning_rate']), (1, 5, -1.0))
            msgs = [image('bgr8', self._next_stamp()) for _ in range(20)]
            msgs.append(image('bgr8', self._next_stamp(), with_square=True))
            got = self._send(msgs, len(msgs))
            self.assertEqual(len(got), len(msgs))
            self.assertGreaterEqual(square_iou(got[-1]), 0.8)
        finally:
            sub.unregister()


if __name__ == '__main__':
    rospy.init_node('silhouette_nodelet_test')
    rostest.rosrun(PKG, 'silhouette_nodelet', SilhouetteNodelet, sys.argv)
