#!/usr/bin/python3
"""Render synthetic human silhouette sequences with torso ground truth, as bags and JSON.

A motion moves one figure; a scene (cross_two, three_people, meet_part) several, whose bags also carry
every person's ground truth in /torsos_ground_truth. Every bag has per frame the visible body part of
each pixel in /parts_ground_truth (mono8: 0 background, 1 torso, 2 pelvis, 3 head, 4 arm_l, 5 arm_r,
6 leg_l, 7 leg_r, 8 noise) and a scene's the front-most person's id in /persons_ground_truth
(docs/evaluation.md); the JSON files have no images.

Examples:
  generate_sequences.py --motion genie --corrupt standard --frames 90 --out-dir /tmp/seq
  generate_sequences.py --motion cross_two --seed 4 --out-dir /tmp/seq   # two people crossing
  generate_sequences.py --all --out-dir /tmp/eval_data       # the standard evaluation set
  generate_sequences.py --demo                               # rewrites rosbag/demo.bag
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from torso_eval import corrupt, sequences  # noqa: E402
from torso_eval.motions import MOTIONS, SCENES  # noqa: E402

PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))


def write_sequence(spec, out_dir, bag=True, json_out=True, compression='bz2', log=print):
    """Render one sequence; returns (bag path or None, json path or None)."""
    os.makedirs(out_dir, exist_ok=True)
    # A bag also carries the part (and person) label images; the JSON file does not.
    rendered = list(sequences.labelled_frames(spec) if bag else sequences.frames(spec))
    bag_path = json_path = None
    if bag:
        from torso_eval import rosio
        bag_path = os.path.join(out_dir, spec.name + '.bag')
        info = {'name': spec.name, 'motion': spec.motion, 'seed': spec.seed, 'corrupt': spec.corrupt}
        rosio.write_bag(bag_path, rendered, info, compression=compression)
    if json_out:
        json_path = os.path.join(out_dir, spec.name + '.json')
        doc = {'name': spec.name, 'motion': spec.motion, 'seed': spec.seed, 'corrupt': spec.corrupt,
               'width': spec.width, 'height': spec.height, 'fps': 30,
               'frames': [item[2] for item in rendered]}
        with open(json_path, 'w') as f:
            json.dump(doc, f, separators=(',', ':'))
    n_fig = sum(item[2]['figure_present'] for item in rendered)
    people = sequences.persons(spec.motion)
    what = '%d people' % people if people > 1 else '%d with a figure' % n_fig
    log('%-22s %4d frames (%s) -> %s' % (spec.name, spec.frames, what, bag_path or json_path))
    return bag_path, json_path


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--motion', choices=sorted(MOTIONS) + sorted(SCENES), default='walk_across',
                   help='the movement (or scene of several people) to render (default walk_across; --list '
                        'describes each)')
    p.add_argument('--frames', type=int, help='frame count (default: the motion\'s own length)')
    p.add_argument('--seed', type=int, default=1, help='seed of the motion\'s variation (phase offsets, speed) and of the corruptions (default 1)')
    p.add_argument('--corrupt', default='none', help=corrupt.HELP)
    p.add_argument('--width', type=int, default=320, help='image width [px] (default 320)')
    p.add_argument('--height', type=int, default=240, help='image height [px] (default 240)')
    p.add_argument('--name', help='output base name (default: MOTION_sSEED)')
    p.add_argument('--out-dir', default='.', help='folder for NAME.bag and NAME.json (default: .)')
    p.add_argument('--all', action='store_true', help='the standard evaluation set: each motion clean and noisy')
    p.add_argument('--demo', action='store_true', help='write rosbag/demo.bag (%s, %d frames, corrupt=%s)'
                   % (sequences.DEMO.motion, sequences.DEMO.frames, sequences.DEMO.corrupt))
    p.add_argument('--list', action='store_true', help='list motions, scenes, corruptions and the standard set')
    p.add_argument('--no-bag', action='store_true', help='JSON only (needs no ROS)')
    p.add_argument('--no-json', action='store_true', help='bag only (ground truth stays in its /torso_ground_truth topic)')
    a = p.parse_args(argv)

    if a.list:
        for name, (_, n, desc) in MOTIONS.items():
            print('%-13s %4d frames  %s' % (name, n, desc))
        print('\nscenes of several people (ground truth per person in /torsos_ground_truth):')
        for name, (_, n, persons, desc) in SCENES.items():
            print('%-13s %4d frames  %d people: %s' % (name, n, persons, desc))
        print('\ncorruptions: ' + corrupt.HELP)
        print('\nstandard set (--all):')
        for s in sequences.standard_set(a.width, a.height):
            print('  %-20s motion=%-12s frames=%-4d seed=%-4d corrupt=%s' % (s.name, s.motion, s.frames, s.seed, s.corrupt))
        return 0
    if a.width < 16 or a.height < 16:
        p.error('--width and --height must be at least 16')
    try:
        corrupt.parse(a.corrupt)
    except ValueError as e:
        p.error(str(e))

    if a.demo:
        d = sequences.DEMO
        write_sequence(d, os.path.join(PACKAGE_DIR, 'rosbag'), json_out=False)
        return 0
    if a.all:
        specs = sequences.standard_set(a.width, a.height)
    else:
        frames = a.frames if a.frames is not None else {**MOTIONS, **SCENES}[a.motion][1]
        if frames < 1:
            p.error('--frames must be positive')
        specs = [sequences.SequenceSpec(a.name or '%s_s%d' % (a.motion, a.seed), a.motion, frames, a.seed,
                                        a.corrupt, a.width, a.height)]
    for spec in specs:
        write_sequence(spec, a.out_dir, bag=not a.no_bag, json_out=not a.no_json)
    return 0


if __name__ == '__main__':
    sys.exit(main())
