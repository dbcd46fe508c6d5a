"""Bag writing and reading. The only module that needs ROS (rosbag, genpy, the torso_tracker messages)."""
import json

import numpy as np

try:
    import genpy
    import rosbag
    from geometry_msgs.msg import Point32, Polygon
    from sensor_msgs.msg import Image, RegionOfInterest
    from std_msgs.msg import Header, String
    from torso_tracker.msg import Segment, TorsoArray, TorsoStamped, TrackedTorso
except ImportError as e:                 # reported by require() with what to do about it
    _IMPORT_ERROR = e
else:
    _IMPORT_ERROR = None

IMAGE_TOPIC = '/silhouette'
TRUTH_TOPIC = '/torso_ground_truth'     # person 1 of a scene, so single-person tools read every bag
TRUTHS_TOPIC = '/torsos_ground_truth'   # scenes only: every person, as a TorsoArray
INFO_TOPIC = '/sequence_info'            # one std_msgs/String of JSON: name, motion, seed, corrupt
PARTS_TOPIC = '/parts_ground_truth'      # mono8 part label image per frame (sequences.labelled_frames)
PERSONS_TOPIC = '/persons_ground_truth'  # scenes only: mono8 person id image per frame
TRACK_TOPIC = '/torso'
TRACKS_TOPIC = '/torsos'
DEBUG_TOPIC = '/debug_image'
FRAME_ID = 'camera'
PART_LABELS = (('head', 'head'), ('arm_r', 'arm'), ('arm_l', 'arm'), ('leg_r', 'leg'), ('leg_l', 'leg'))


def require():
    if _IMPORT_ERROR is not None:
        raise SystemExit('error: cannot import the ROS python modules (%s).\n'
                         'Use /usr/bin/python3 with python3-rosbag installed, and source the workspace that '
                         'built torso_tracker\'s messages, e.g. `source build/devel/setup.bash`.' % _IMPORT_ERROR)


def _polygon(points):
    return Polygon(points=[Point32(x=float(x), y=float(y), z=0.0) for x, y in points])


def _area(points):
    p = np.asarray(points, dtype=np.float64)
    if len(p) < 3:
        return 0.0
    return float(0.5 * abs(np.dot(p[:, 0], np.roll(p[:, 1], 1)) - np.dot(p[:, 1], np.roll(p[:, 0], 1))))


def header(index, stamp_ns):
    return Header(seq=index, stamp=genpy.Time(stamp_ns // 10 ** 9, stamp_ns % 10 ** 9), frame_id=FRAME_ID)


def image_msg(img, hdr):
    h, w = img.shape
    return Image(header=hdr, height=h, width=w, encoding='mono8', is_bigendian=0, step=w,
                 data=np.ascontiguousarray(img, dtype=np.uint8).tobytes())


def _roi(box):
    x, y, w, h = box
    return RegionOfInterest(x_offset=x, y_offset=y, width=w, height=h)


def _set_torso(msg, truth):
    """box, confidence = visible fraction, segments = [torso polygon], torso_segment 0 (when there is
    a torso): the fields TorsoStamped and TrackedTorso share."""
    msg.torso_segment, msg.confidence = -1, 0.0
    if truth['torso_present']:
        msg.box = _roi(truth['torso_box'])
        msg.confidence = float(truth['visible_fraction'])
        msg.torso_segment = 0
        msg.segments.append(Segment(polygon=_polygon(truth['torso_polygon']),
                                    area=_area(truth['torso_polygon']), label='torso'))


def truth_msg(truth, hdr):
    """TorsoStamped ground truth: torso first (torso_segment 0), then head, arms, legs."""
    msg = TorsoStamped(header=hdr)
    _set_torso(msg, truth)
    if truth['figure_present']:
        for group, label in PART_LABELS:
            poly = truth['parts'][group]['polygon']
            if poly:
                msg.segments.append(Segment(polygon=_polygon(poly), area=_area(poly), label=label))
    return msg


def truth_array_msg(truth, hdr):
    """TorsoArray ground truth of a scene: one TrackedTorso per person in the image, lowest id first
    (track_id = person id, state "tracked", box = torso box, confidence = visible fraction, figure_box,
    segments = [torso polygon], age and missed 0); primary = index of person 1, -1 when it is not in
    the image."""
    msg = TorsoArray(header=hdr, primary=-1)
    for person in truth['persons']:
        if not person['figure_present']:
            continue
        entry = TrackedTorso(track_id=person['id'], state='tracked', figure_box=_roi(person['figure_box']))
        _set_torso(entry, person)
        if person['id'] == 1:
            msg.primary = len(msg.torsos)
        msg.torsos.append(entry)
    return msg


def write_bag(path, items, info, compression='bz2'):
    """items: iterable of (index, image, truth) or (index, image, truth, labels) as
    sequences.labelled_frames() yields them. Writes /silhouette, /torso_ground_truth, for a scene
    (truth has 'persons') /torsos_ground_truth, at the first stamp /sequence_info (info as JSON) and,
    with labels, /parts_ground_truth and for a scene /persons_ground_truth (mono8, the image's header)."""
    require()
    with rosbag.Bag(path, 'w', compression=compression) as bag:
        for item in items:
            index, img, truth = item[:3]
            labels = item[3] if len(item) > 3 else None
            hdr = header(index, truth['stamp_ns'])
            if index == 0:
                bag.write(INFO_TOPIC, String(data=json.dumps(info, sort_keys=True)), hdr.stamp)
            bag.write(IMAGE_TOPIC, image_msg(img, hdr), hdr.stamp)
            bag.write(TRUTH_TOPIC, truth_msg(truth, hdr), hdr.stamp)
            if 'persons' in truth:
                bag.write(TRUTHS_TOPIC, truth_array_msg(truth, hdr), hdr.stamp)
            if labels is not None:
                bag.write(PARTS_TOPIC, image_msg(labels['parts'], hdr), hdr.stamp)
                if labels.get('persons') is not None:
                    bag.write(PERSONS_TOPIC, image_msg(labels['persons'], hdr), hdr.stamp)


def image_array(msg):
    """sensor_msgs/Image (mono8/8UC1 or bgr8/rgb8) to a numpy array."""
    channels = 3 if msg.encoding in ('bgr8', 'rgb8') else 1
    a = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.step)[:, :msg.width * channels]
    a = a.reshape(msg.height, msg.width, channels)
    if msg.encoding == 'rgb8':
        a = a[:, :, ::-1]
    return a[:, :, 0] if channels == 1 else a


def box_tuple(roi):
    return (roi.x_offset, roi.y_offset, roi.width, roi.height)


def read_topics(path, topics):
    """{topic: [msg, ...]} in bag order."""
    require()
    out = {t: [] for t in topics}
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(topics=list(topics)):
            out[topic].append(msg)
    return out


DEPTH_TOPIC = '/camera/depth/image_raw'
DEPTH_INFO_TOPIC = '/camera/depth/camera_info'
DEPTH_FRAME_ID = 'camera_depth_optical_frame'


def depth_msg(depth_mm, hdr):
    """uint16 millimetres as a 16UC1 sensor_msgs/Image (little-endian)."""
    h, w = depth_mm.shape
    return Image(header=hdr, height=h, width=w, encoding='16UC1', is_bigendian=0, step=2 * w,
                 data=np.ascontiguousarray(depth_mm, dtype='<u2').tobytes())


def camera_info_msg(info, hdr):
    from sensor_msgs.msg import CameraInfo
    return CameraInfo(header=hdr, width=info['width'], height=info['height'], K=info['K'], P=info['P'],
                      D=info['D'], R=[1, 0, 0, 0, 1, 0, 0, 0, 1], distortion_model=info['distortion_model'])


def write_depth_bag(path, items, info, camera_info, compression='bz2'):
    """items: (index, depth mm, perfect silhouette, truth) as depth.frames() yields them. Writes the depth
    image and camera_info (frame DEPTH_FRAME_ID), the perfect silhouette on /silhouette, the torso ground
    truth on /torso_ground_truth and /sequence_info (info as JSON, first stamp)."""
    require()
    with rosbag.Bag(path, 'w', compression=compression) as bag:
        for index, depth_mm, sil, truth in items:
            hdr = header(index, truth['stamp_ns'])
            hdr.frame_id = DEPTH_FRAME_ID
            if index == 0:
                bag.write(INFO_TOPIC, String(data=json.dumps(info, sort_keys=True)), hdr.stamp)
            bag.write(DEPTH_TOPIC, depth_msg(depth_mm, hdr), hdr.stamp)
            bag.write(DEPTH_INFO_TOPIC, camera_info_msg(camera_info, hdr), hdr.stamp)
            bag.write(IMAGE_TOPIC, image_msg(sil, hdr), hdr.stamp)
            bag.write(TRUTH_TOPIC, truth_msg(truth, hdr), hdr.stamp)
