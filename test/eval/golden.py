#!/usr/bin/python3
"""Fingerprints of the generator's output, to prove that a change of the generator leaves the existing
silhouettes and ground truth byte for byte as they were.

Per sequence: the SHA-256 of every frame's silhouette bytes (in order), of the JSON file
generate_sequences.py writes, and, per topic, of the serialized messages (with their stamps) of the
bag topics that existed when the fingerprints were recorded (/silhouette, /torso_ground_truth,
/torsos_ground_truth, /sequence_info); topics added later are not part of the fingerprint.

  golden.py --write     records test/eval/golden_hashes.json (only when the output is meant to change)
  golden.py             compares with it, exit 1 on a difference
  golden.py --full [--write]   the same for the whole standard set (20 sequences, about a minute)
test_golden.py runs the comparison of the short set.
"""
import hashlib
import json
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', '..', 'scripts'))
from torso_eval import sequences  # noqa: E402
from torso_eval.motions import MOTIONS, SCENES  # noqa: E402

HASHES = os.path.join(HERE, 'golden_hashes.json')
FULL_HASHES = os.path.join(HERE, 'golden_hashes_full.json')   # the whole standard set (--full)
FRAMES = 12
OLD_TOPICS = ('/silhouette', '/torso_ground_truth', '/torsos_ground_truth', '/sequence_info')


def specs():
    """Every motion and scene clean and with the standard corruption (the standard set's seeds, FRAMES
    frames), the demo sequence, and a small corrupted image size."""
    out = []
    for k, motion in enumerate(list(MOTIONS) + list(SCENES)):
        out.append(sequences.SequenceSpec(motion + '_clean', motion, FRAMES, 100 + k, 'none'))
        out.append(sequences.SequenceSpec(motion + '_noisy', motion, FRAMES, 200 + k, 'standard'))
    out.append(sequences.DEMO)
    out.append(sequences.SequenceSpec('dance_small', 'dance', 40, 9, 'drop:0.1', 160, 120))
    return out


def fingerprint(spec):
    """{'silhouettes': hex, 'json': hex, 'topics': {topic: hex}} of one sequence, from one rendering
    (the silhouettes as the bag's /silhouette carries them; without rosbag from sequences.frames() and
    no 'topics')."""
    from generate_sequences import write_sequence
    try:
        import rosbag
        from torso_eval import rosio
        rosio.require()
        have_ros = True
    except (ImportError, SystemExit):
        have_ros = False
    sil = hashlib.sha256()
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        bag_path, json_path = write_sequence(spec, tmp, bag=have_ros, compression='none', log=lambda _: None)
        with open(json_path, 'rb') as f:
            out['json'] = hashlib.sha256(f.read()).hexdigest()
        if not have_ros:
            for _, img, _ in sequences.frames(spec):
                sil.update(img.tobytes())
            out['silhouettes'] = sil.hexdigest()
            return out
        topics = {}
        with rosbag.Bag(bag_path) as b:
            for topic, raw, t in b.read_messages(topics=list(OLD_TOPICS), raw=True):
                d = topics.setdefault(topic, hashlib.sha256())
                d.update(raw[0].encode() + raw[2].encode() + raw[1] + str(t.to_nsec()).encode())
            for _, msg, _ in b.read_messages(topics=[rosio.IMAGE_TOPIC]):
                sil.update(rosio.image_array(msg).tobytes())
        out['silhouettes'] = sil.hexdigest()
        out['topics'] = {k: v.hexdigest() for k, v in sorted(topics.items())}
    return out


def compute(full=False):
    return {s.name: fingerprint(s) for s in (sequences.standard_set() if full else specs())}


def main(argv):
    full = '--full' in argv
    path = FULL_HASHES if full else HASHES
    got = compute(full)
    if '--write' in argv:
        with open(path, 'w') as f:
            json.dump(got, f, indent=1, sort_keys=True)
            f.write('\n')
        print('wrote %s (%d sequences)' % (path, len(got)))
        return 0
    with open(path) as f:
        want = json.load(f)
    bad = [n for n in want if got.get(n) != want[n]]
    for n in bad:
        print('DIFFERENT: %s\n  recorded %s\n  now      %s' % (n, want[n], got.get(n)))
    print('%d of %d sequences identical' % (len(want) - len(bad), len(want)))
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
