#!/usr/bin/python3
"""The README's pictures of the camera pipeline on the real video: track_bag --camera over the first
--frames frames of vtest.avi (never later ones), then, on the camera frames, every published /torsos box that is
not held (tracked, or inside a merge) with its track id (one colour per id):
  docs/images/camera_strip.png   6 frames, 3 x 2, 384 px wide each, with the frame number and the ids
  docs/images/camera.gif         --gif-first .. --gif-first + --gif-frames, every second frame, 256 px wide
Needs the workspace sourced (track_bag, torso_tracker messages) and python3-pil for the GIF.

Example: scripts/make_camera_images.py --out docs/images
"""
import argparse
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from torso_eval import rosio  # noqa: E402

VTEST = '/usr/share/doc/opencv-doc/examples/data/vtest.avi'


def colour(track_id):
    hue = (track_id * 47) % 180
    hsv = np.uint8([[[hue, 220, 255]]])
    return tuple(int(c) for c in cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)[0, 0])


def draw(frame, torsos, index):
    img = frame.copy()
    for t in torsos.torsos if torsos is not None else []:
        x, y, w, h = rosio.box_tuple(t.box)
        # Every seen track (tracked or inside a merge), whatever its confidence: the calibrated confidence,
        # fitted on generated figures, is low on this video (median 0.04 for boxes with IoU >= 0.5). Held
        # entries (nobody seen there) are not drawn.
        if w <= 0 or t.state == 'held':
            continue
        c = colour(t.track_id)
        cv2.rectangle(img, (int(x), int(y)), (int(x + w), int(y + h)), c, 2)
        cv2.putText(img, str(t.track_id), (int(x), int(y) - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(img, str(t.track_id), (int(x), int(y) - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.6, c, 1, cv2.LINE_AA)
    cv2.putText(img, 'frame %d' % index, (10, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.9, (0, 0, 0), 4, cv2.LINE_AA)
    cv2.putText(img, 'frame %d' % index, (10, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.9, (255, 255, 255), 2, cv2.LINE_AA)
    return img


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--video', default=VTEST)
    p.add_argument('--frames', type=int, default=300, help='frames used (vtest: 0-299 only; default 300)')
    p.add_argument('--out', default=os.path.join(HERE, '..', 'docs', 'images'))
    p.add_argument('--track-bag', default='track_bag', help='track_bag executable (default: rosrun torso_tracker track_bag)')
    p.add_argument('--gif-first', type=int, default=150)
    p.add_argument('--gif-frames', type=int, default=60)
    a = p.parse_args(argv)
    if os.path.basename(a.video) == 'vtest.avi' and a.frames > 300:
        p.error('--frames %d: vtest.avi frames 300 and later are held out (use at most 300)' % a.frames)
    rosio.require()
    os.makedirs(a.out, exist_ok=True)
    cmd = ['rosrun', 'torso_tracker', 'track_bag'] if a.track_bag == 'track_bag' else [a.track_bag]
    with tempfile.TemporaryDirectory() as tmp:
        bag = os.path.join(tmp, 'camera.bag')
        subprocess.run(cmd + ['--camera', '--input', a.video, '--output', bag, '--max-frames', str(a.frames),
                              '--fps', '10', '--quiet'], check=True, stdout=subprocess.DEVNULL)
        torsos = {m.header.seq: m for m in rosio.read_topics(bag, [rosio.TRACKS_TOPIC])[rosio.TRACKS_TOPIC]}
    cap = cv2.VideoCapture(a.video)
    drawn = []
    while len(drawn) < a.frames:
        ok, frame = cap.read()
        if not ok:
            break
        i = len(drawn)
        drawn.append(cv2.resize(draw(frame, torsos.get(i), i), (384, 288), interpolation=cv2.INTER_AREA))
    cap.release()
    picks = [round(k * (len(drawn) - 1) / 5) for k in range(6)]
    tiles = [cv2.copyMakeBorder(drawn[k], 2, 2, 2, 2, cv2.BORDER_CONSTANT, value=(255, 255, 255)) for k in picks]
    strip = np.vstack([np.hstack(tiles[:3]), np.hstack(tiles[3:])])
    strip_path = os.path.join(a.out, 'camera_strip.png')
    try:  # a 128-colour palette keeps the committed picture small (~1 MB as true colour)
        from PIL import Image
        Image.fromarray(cv2.cvtColor(strip, cv2.COLOR_BGR2RGB)).quantize(colors=128, method=Image.MEDIANCUT).save(
            strip_path, optimize=True)
    except ImportError:
        cv2.imwrite(strip_path, strip, [cv2.IMWRITE_PNG_COMPRESSION, 9])
    print('make_camera_images: %s (frames %s, %d KB)' % (strip_path, picks, os.path.getsize(strip_path) // 1024))
    try:
        from PIL import Image
    except ImportError:
        print('make_camera_images: python3-pil missing: no GIF', file=sys.stderr)
        return 0
    last = min(len(drawn), a.gif_first + a.gif_frames)
    images = [Image.fromarray(cv2.cvtColor(cv2.resize(drawn[i], (256, 192), interpolation=cv2.INTER_AREA),
                                           cv2.COLOR_BGR2RGB)) for i in range(a.gif_first, last, 2)]
    palette = images[len(images) // 2].quantize(colors=64, method=Image.MEDIANCUT)
    frames = [im.quantize(palette=palette, dither=Image.NONE) for im in images]
    gif_path = os.path.join(a.out, 'camera.gif')
    frames[0].save(gif_path, save_all=True, append_images=frames[1:], duration=200, loop=0, optimize=True)
    print('make_camera_images: %s (frames %d-%d, every second one at 5 fps: real time, %d KB)'
          % (gif_path, a.gif_first, last - 1, os.path.getsize(gif_path) // 1024))
    return 0


if __name__ == '__main__':
    sys.exit(main())
