"""Small bags of drawn silhouettes for the ROS tests (no network, no other package's data)."""
import cv2
import numpy as np
import rosbag
import rospy
from sensor_msgs.msg import Image
from std_msgs.msg import String


def figure(width=160, height=120, dx=0):
    img = np.zeros((height, width), np.uint8)
    cx = width // 2 + dx
    cv2.circle(img, (cx, 18), 9, 255, -1)
    cv2.rectangle(img, (cx - 14, 28), (cx + 14, 68), 255, -1)
    cv2.line(img, (cx - 14, 32), (cx - 32, 62), 255, 7)
    cv2.line(img, (cx + 14, 32), (cx + 32, 62), 255, 7)
    cv2.line(img, (cx - 8, 66), (cx - 14, 112), 255, 9)
    cv2.line(img, (cx + 8, 66), (cx + 14, 112), 255, 9)
    return img


def image_msg(mono, stamp, seq, frame_id='camera'):
    msg = Image()
    msg.header.seq = seq
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.height, msg.width = mono.shape
    msg.encoding = 'mono8'
    msg.is_bigendian = 0
    msg.step = msg.width
    msg.data = mono.tobytes()
    return msg


def write_walk_bag(path, frames=30, topic='/silhouette', rate=10.0, extra_topic=True, empty_every=0):
    """A figure walking right; every `empty_every`-th frame has no figure. Returns the written headers."""
    headers = []
    t0 = rospy.Time(1600000000)
    with rosbag.Bag(path, 'w') as bag:
        for i in range(frames):
            stamp = t0 + rospy.Duration.from_sec(i / rate)
            mono = figure(dx=i % 40 - 20)
            if empty_every and i % empty_every == empty_every - 1:
                mono[:] = 0
            msg = image_msg(mono, stamp, seq=i, frame_id='walk_cam')
            bag.write(topic, msg, stamp)
            headers.append(msg.header)
            if extra_topic:
                bag.write('/notes', String(data='frame %d' % i), stamp)
    return headers
