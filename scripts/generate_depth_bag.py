#!/usr/bin/python3
"""Render depth sequences of the generator's figures in a room (torso_eval/depth.py: floor, back wall,
a structured-light sensor model) as bags with a JSON sidecar of the 3-D torso ground truth.

Each bag: /camera/depth/image_raw (16UC1 mm), /camera/depth/camera_info, /silhouette (the perfect
silhouette), /torso_ground_truth, /sequence_info. NAME.json beside it: per frame the torso box, the
torso centre in 3-D (metres, optical frame camera_depth_optical_frame) and the pelvis distance.

Examples:
  generate_depth_bag.py --seed 3 --out-dir /tmp/depth            # one sequence (training seed)
  generate_depth_bag.py --set held-out --out-dir /tmp/depth      # the held-out seeds 1000..1013
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from torso_eval import depth  # noqa: E402


def write(spec, out_dir, bag=True, log=print):
    os.makedirs(out_dir, exist_ok=True)
    cam = depth.camera_info_dict(spec.width, spec.height)
    rendered = list(depth.frames(spec))
    bag_path = os.path.join(out_dir, spec.name + '.bag') if bag else None
    if bag:
        from torso_eval import rosio
        info = {'name': spec.name, 'motion': spec.motion, 'seed': spec.seed, 'depth': True}
        rosio.write_depth_bag(bag_path, rendered, info, cam)
    keep = ('index', 'stamp_ns', 'torso_present', 'torso_box', 'figure_present', 'torso_centre_3d',
            'torso_centre_px', 'distance', 'visible_fraction')
    doc = {'name': spec.name, 'motion': spec.motion, 'seed': spec.seed, 'camera_info': cam,
           'frames': [{k: t[k] for k in keep} for _, _, _, t in rendered]}
    json_path = os.path.join(out_dir, spec.name + '.json')
    with open(json_path, 'w') as f:
        json.dump(doc, f, separators=(',', ':'))
    log('%-26s %3d frames -> %s' % (spec.name, spec.frames, bag_path or json_path))
    return bag_path, json_path


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--seed', type=int, action='append', help='one sequence per seed (repeatable)')
    p.add_argument('--set', choices=('training', 'held-out'), help='the training (1..10) or held-out seeds')
    p.add_argument('--frames', type=int, default=90)
    p.add_argument('--width', type=int, default=320)
    p.add_argument('--height', type=int, default=240)
    p.add_argument('--out-dir', required=True)
    a = p.parse_args(argv)
    seeds = list(a.seed or [])
    if a.set:
        seeds += list(depth.TRAINING_SEEDS if a.set == 'training' else depth.HELD_OUT_SEEDS)
    if not seeds:
        p.error('give --seed or --set')
    for spec in depth.depth_set(seeds, a.frames, a.width, a.height):
        write(spec, a.out_dir)
    return 0


if __name__ == '__main__':
    sys.exit(main())
