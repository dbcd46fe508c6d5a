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


def write_depth_bag(path, frames=3, width=160, height=120, compression='none'):
    """track_bag --depth-topic input: the figure at 2 m before a wall at 4 m as 16UC1 millimetres on
    /camera/depth/image_raw and a plumb_bob sensor_msgs/CameraInfo (D of 5 zeros) on /camera/depth/camera_info."""
    from sensor_msgs.msg import CameraInfo
    t0 = rospy.Time(1600000000)
    f = 0.9 * width
    with rosbag.Bag(path, 'w', compression=compression) as bag:
        for i in range(frames):
            stamp = t0 + rospy.Duration(i / 10.0)
            depth = np.where(figure(width, height, dx=2 * i) > 0, 2000, 4000).astype('<u2')
            msg = Image(height=height, width=width, encoding='16UC1', is_bigendian=0, step=2 * width,
                        data=depth.tobytes())
            msg.header.seq, msg.header.stamp, msg.header.frame_id = i, stamp, 'camera_depth_optical_frame'
            info = CameraInfo(width=width, height=height, distortion_model='plumb_bob', D=[0.0] * 5,
                              K=[f, 0, width / 2.0, 0, f, height / 2.0, 0, 0, 1], R=[1, 0, 0, 0, 1, 0, 0, 0, 1],
                              P=[f, 0, width / 2.0, 0, 0, f, height / 2.0, 0, 0, 0, 1, 0])
            info.header = msg.header
            bag.write('/camera/depth/image_raw', msg, stamp)
            bag.write('/camera/depth/camera_info', info, stamp)
