#!/bin/bash
# make_readme_images.sh [BAG]: the README's pictures from a real run. Runs track_bag --debug over BAG
# (default rosbag/demo.bag) and makes, from its /debug_image frames:
#   docs/images/debug_strip.png     a strip of 6 evenly spaced debug images, each labelled with its frame
#   docs/images/demo.gif            every second frame as an animated GIF (needs ImageMagick's convert)
# and the same strip over the generator's two-person crossing (cross_two, seed 107, as in the standard set):
#   docs/images/several_people.png
# BUILD=<build dir> picks the devel space (default: the Makefile's .devel); OUT_DIR=<dir> writes elsewhere.
set -eo pipefail
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
REPO=$(cd "$(dirname "$0")/.." && pwd)
BAG=${1:-$REPO/rosbag/demo.bag}
OUT_DIR=${OUT_DIR:-$REPO/docs/images}
SETUP=
for s in "${BUILD:+$BUILD/devel/setup.bash}" "$REPO/.devel/setup.bash" "$REPO/build/devel/setup.bash"; do
  [ -n "$s" ] && [ -f "$s" ] && { SETUP=$s; break; }
done
[ -n "$SETUP" ] || { echo "make_readme_images: no devel space; run make build (or set BUILD)" >&2; exit 1; }
source "$SETUP"
WORK=$(mktemp -d /tmp/readme_images.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$OUT_DIR"

# strip BAG NAME: track_bag --debug over BAG, frames into $WORK/NAME/frames, the strip into $OUT_DIR/NAME.png.
strip() {
mkdir -p "$WORK/$2"
rosrun torso_tracker track_bag --input "$1" --output "$WORK/$2/debug.bag" --debug --quiet
/usr/bin/python3 - "$WORK/$2/debug.bag" "$WORK/$2/frames" "$OUT_DIR/$2.png" <<'PY'
import os, sys
import cv2, numpy as np, rosbag
bag_path, frames_dir, strip_path = sys.argv[1:4]
os.makedirs(frames_dir)
frames, torsos = [], {}
with rosbag.Bag(bag_path) as bag:
    for topic, msg, _ in bag.read_messages(topics=['/debug_image', '/torso']):
        if topic == '/torso':
            torsos[msg.header.seq] = msg
        else:
            assert msg.encoding == 'bgr8', msg.encoding
            rows = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.step)
            frames.append((msg.header.seq, rows[:, :msg.width * 3].reshape(msg.height, msg.width, 3).copy()))
if not frames:
    sys.exit('make_readme_images: no /debug_image in %s' % bag_path)
for i, (_, img) in enumerate(frames):
    cv2.imwrite(os.path.join(frames_dir, '%04d.png' % i), img)
# Strip: 6 evenly spaced frames among those with a torso (all frames if none has), 3 x 2, 480 px wide
# each, a caption bar under each.
n = 6
with_torso = [i for i, (seq, _) in enumerate(frames) if seq in torsos and torsos[seq].box.width > 0] \
    or list(range(len(frames)))
picks = [with_torso[round(k * (len(with_torso) - 1) / (n - 1))] for k in range(n)]
h0, w0 = frames[0][1].shape[:2]
w = min(w0, 480)
h = round(h0 * w / w0)
tiles = []
for k in picks:
    seq, img = frames[k]
    tile = np.full((h + 22, w, 3), 255, np.uint8)
    tile[:h] = cv2.resize(img, (w, h), interpolation=cv2.INTER_AREA)
    t = torsos.get(seq)
    caption = 'frame %d' % k + ('  confidence %.2f' % t.confidence if t is not None and t.box.width else '  no torso')
    cv2.putText(tile, caption, (6, h + 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    tiles.append(cv2.copyMakeBorder(tile, 3, 3, 3, 3, cv2.BORDER_CONSTANT, value=(255, 255, 255)))
rows = [np.hstack(tiles[r * 3:(r + 1) * 3]) for r in range(2)]
cv2.imwrite(strip_path, np.vstack(rows), [cv2.IMWRITE_PNG_COMPRESSION, 9])
print('make_readme_images: %d debug frames; strip of frames %s -> %s' % (len(frames), picks, strip_path))
PY
echo "make_readme_images: wrote $OUT_DIR/$2.png ($(du -k "$OUT_DIR/$2.png" | cut -f1) KB)"
}

strip "$BAG" debug_strip
/usr/bin/python3 "$REPO/scripts/generate_sequences.py" --motion cross_two --seed 107 --name cross_two \
  --out-dir "$WORK" --no-json > /dev/null
strip "$WORK/cross_two.bag" several_people
if command -v convert >/dev/null && convert -version 2>/dev/null | grep -q ImageMagick; then
  # Every second frame at 15 fps (the bag's 30 fps, halved), looped, 64 colours.
  # (A file list, not @list: Debian's ImageMagick policy forbids @ paths.)
  all=("$WORK"/debug_strip/frames/*.png)
  gif=()
  for ((i = 0; i < ${#all[@]}; i += 2)); do gif+=("${all[i]}"); done
  convert -delay 7 -loop 0 "${gif[@]}" -colors 64 -layers Optimize "$OUT_DIR/demo.gif"
  echo "make_readme_images: wrote $OUT_DIR/demo.gif ($(du -k "$OUT_DIR/demo.gif" | cut -f1) KB)"
else
  echo "make_readme_images: ImageMagick's convert missing (apt-get install imagemagick): no demo.gif" >&2
fi
