#!/usr/bin/python3
"""rostest: parameters from a launch file's YAML are applied exactly or rejected alone, and what
dynamic_reconfigure (dynparam get) and the parameter server report is what runs (issue 19)."""
import math
import sys
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from dynamic_reconfigure.client import Client
from sensor_msgs.msg import Image
from torso_tracker.msg import TorsoArray

PKG = 'torso_tracker'
HOSTILE = '/hostile/torso_tracker'
ONE_PERSON = '/one_person/torso_tracker'


def config(node):
    return Client(node, timeout=30).get_configuration(timeout=30)


def two_people(stamp):
    """Two block figures (head, torso, legs) far apart in a 320x240 mono8 silhouette."""
    img = np.zeros((240, 320), np.uint8)
    for cx in (80, 240):
        yy, xx = np.ogrid[:240, :320]
        img[(yy - 40) ** 2 + (xx - cx) ** 2 <= 14 ** 2] = 255
        img[56:150, cx - 25:cx + 25] = 255
        img[150:225, cx - 22:cx - 6] = 255
        img[150:225, cx + 6:cx + 22] = 255
    msg = Image(height=240, width=320, encoding='mono8', is_bigendian=0, step=320, data=img.tobytes())
    msg.header.stamp = stamp
    msg.header.frame_id = 'camera'
    return msg


class LaunchParams(unittest.TestCase):
    def expect_server_is_config(self, node):
        """rosparam get gives what dynamic_reconfigure reports, for every parameter of the cfg."""
        cfg = config(node)
        for name, value in cfg.items():
            if name == 'groups':
                continue
            self.assertEqual(rospy.get_param(node + '/' + name), value, name)

    def test_bad_values_of_a_launch_yaml_are_rejected_alone_and_good_ones_applied(self):
        cfg = config(HOSTILE)
        expected = {'sigma': 1.5, 'threshold': 80, 'num_segments': 6, 'max_figures': 12, 'run_quantile': 0.55,
                    'torso_top': 0.175, 'torso_bottom': 0.48, 'max_missed_frames': 5, 'hold_frames': 12}
        for name, value in expected.items():
            self.assertEqual(cfg[name], value, name)
        self.expect_server_is_config(HOSTILE)

    def test_a_nan_does_not_drop_the_good_value_next_to_it(self):
        cfg = config(ONE_PERSON)
        self.assertEqual(cfg['sigma'], 1.5)
        self.assertEqual(cfg['max_figures'], 1)
        self.expect_server_is_config(ONE_PERSON)

    def test_silhouette_nodelet_follows_the_same_rules(self):
        cfg = config('/silhouette')
        self.assertEqual((cfg['history'], cfg['learning_rate'], cfg['model_width'], cfg['open_size']),
                         (300, 0.002, 384, 5))
        self.expect_server_is_config('/silhouette')

    def test_reconfigure_reports_the_state_in_effect_after_a_rejection(self):
        client = Client(HOSTILE, timeout=30)
        client.update_configuration({'sigma': 2.0})
        answer = client.update_configuration({'sigma': float('nan'), 'hold_frames': 20})
        self.assertEqual(answer['sigma'], 2.0)
        self.assertEqual(answer['hold_frames'], 20)
        answer = client.update_configuration({'torso_top': 0.9})
        self.assertEqual(answer['torso_top'], 0.175)
        self.assertEqual(config(HOSTILE)['torso_top'], 0.175)
        self.assertEqual(config(HOSTILE)['sigma'], 2.0)
        self.expect_server_is_config(HOSTILE)
        client.update_configuration({'sigma': 1.5, 'hold_frames': 12})

    def test_max_figures_from_the_launch_file_is_the_one_in_effect(self):
        seen = {'hostile': [], 'one_person': []}
        lock = threading.Lock()

        def on(key):
            def cb(msg):
                with lock:
                    seen[key].append(len(msg.torsos))
            return cb
        subs = [rospy.Subscriber('/%s/torsos' % k, TorsoArray, on(k), queue_size=100) for k in seen]
        pub = rospy.Publisher('/two_people', Image, queue_size=100)
        # Both nodelets share the manager's connection; each answers once it has subscribed (lazy).
        stamp = rospy.Time(1600000000)
        deadline = time.time() + 60
        i = 0
        while time.time() < deadline:
            with lock:
                if min(len(v) for v in seen.values()) >= 12:
                    break
            pub.publish(two_people(stamp + rospy.Duration(0.1 * i)))
            i += 1
            time.sleep(0.1)
        for s in subs:
            s.unregister()
        with lock:
            self.assertEqual(max(seen['one_person']), 1, seen['one_person'])
            self.assertEqual(seen['hostile'][-1], 2, seen['hostile'])


if __name__ == '__main__':
    rospy.init_node('launch_params_test')
    rostest.rosrun(PKG, 'launch_params', LaunchParams, sys.argv)
