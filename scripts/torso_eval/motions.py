"""Parametric motions modelled on the thesis's test sequences (section 4.3).

Each motion maps (frame index, frame count, per-sequence variation) to a Pose. The variation v is drawn
once per sequence from the seed (phase offsets, small speed changes), so a seed fixes the sequence.
"""
import math

from .body import Pose

FPS = 30.0
TAU = 2 * math.pi


def _gait(phase, swing=25.0, knee=55.0, arm=20.0, abd=8.0):
    """Legs and arms of a walking cycle at the given phase (radians)."""
    def leg(p):
        return (swing * math.sin(p), 3.0, 5.0 + knee * max(0.0, math.sin(p + math.pi / 3)))

    def arm_(p):
        return (-arm * math.sin(p), abd, 15.0 + 12.0 * max(0.0, -math.sin(p)))
    return ({'r': arm_(phase), 'l': arm_(phase + math.pi)},
            {'r': leg(phase), 'l': leg(phase + math.pi)})


def walk_across(i, n, v):
    t = i / FPS
    # A three-quarter view: in full profile the near arm covers most of the narrow torso.
    arms, legs = _gait(TAU * t / (1.1 * v['speed']) + v['phase'], abd=14.0)
    return Pose(x=0.15 + 0.7 * i / max(1, n - 1), ground=0.92, height=0.72, yaw=50.0,
                torso_pitch=4.0, arms=arms, legs=legs)


def walk_towards(i, n, v):
    t, f = i / FPS, i / max(1, n - 1)
    arms, legs = _gait(TAU * t / (1.1 * v['speed']) + v['phase'])
    return Pose(x=0.5 + 0.06 * math.sin(TAU * 0.3 * t + v['phase']), ground=0.62 + 0.34 * f,
                height=0.35 + 0.5 * f, yaw=8.0 * math.sin(TAU * 0.2 * t), arms=arms, legs=legs)


def hop_turn(i, n, v):
    t, f = i / FPS, i / max(1, n - 1)
    hop = abs(math.sin(math.pi * 2.0 * t * v['speed']))      # two hops a second
    circle = TAU * f + v['phase']
    distract = math.sin(TAU * 0.7 * t + v['phase'])
    arms = {'r': (25.0 * distract, 45.0 + 25.0 * math.sin(TAU * 1.3 * t), 30.0 + 30.0 * hop),
            'l': (-20.0 * distract, 40.0 + 20.0 * math.cos(TAU * 0.9 * t), 35.0)}
    legs = {'r': (40.0 + 10.0 * distract, 8.0, 85.0),        # the tucked-up leg
            'l': (5.0, 3.0, 25.0 * (1.0 - hop))}             # the standing leg bends on landing
    return Pose(x=0.5 + 0.13 * math.cos(circle), ground=0.93 - 0.07 * hop,
                height=0.66 + 0.05 * math.sin(circle), yaw=360.0 * f + 30.0 * v['phase'],
                torso_lean=6.0 * distract, torso_pitch=8.0, arms=arms, legs=legs)


def squat(i, n, v):
    t = i / FPS
    d = 0.5 - 0.5 * math.cos(TAU * t / (1.5 * v['speed']))   # 0 standing .. 1 deep squat
    arms = {s: (85.0 * d, 8.0 + 4.0 * d, 10.0) for s in 'rl'}
    legs = {s: (100.0 * d, 6.0 + 6.0 * d, 3.0 + 117.0 * d) for s in 'rl'}
    return Pose(x=0.5, ground=0.92, height=0.72, yaw=25.0, torso_pitch=35.0 * d, head_pitch=-20.0 * d,
                arms=arms, legs=legs)


def genie(i, n, v):
    t, p = i / FPS, v['phase']
    # Abduction swings well past zero, so the forearms cross in front of the chest.
    arms = {'r': (65.0 + 45.0 * math.sin(TAU * 0.7 * t + p), 25.0 + 70.0 * math.sin(TAU * 0.45 * t + p),
                  50.0 + 45.0 * math.sin(TAU * 1.1 * t)),
            'l': (60.0 + 45.0 * math.sin(TAU * 0.6 * t + 2.0), 20.0 + 70.0 * math.sin(TAU * 0.5 * t + 4.0),
                  55.0 + 40.0 * math.sin(TAU * 0.9 * t + 1.0))}
    return Pose(x=0.5 + 0.05 * math.sin(TAU * 0.25 * t), ground=0.92, height=0.72,
                yaw=10.0 * math.sin(TAU * 0.3 * t + p), torso_lean=8.0 * math.sin(TAU * 0.4 * t),
                arms=arms)


def tharp(i, n, v):
    t, f = i / FPS, i / max(1, n - 1)
    passe = max(0.0, math.sin(math.pi * f * 2.0))            # the right leg lifts twice
    arms = {s: (10.0 + 10.0 * math.sin(TAU * 0.25 * t), 155.0 + 8.0 * math.sin(TAU * 0.3 * t), 25.0)
            for s in 'rl'}
    legs = {'r': (35.0 * passe, 3.0 + 35.0 * passe, 3.0 + 80.0 * passe), 'l': (0.0, 3.0, 3.0)}
    return Pose(x=0.5 + 0.04 * math.sin(TAU * 0.2 * t), ground=0.93, height=0.62,
                yaw=270.0 * f * v['speed'] + 20.0 * v['phase'], torso_pitch=3.0, arms=arms, legs=legs)


def dance(i, n, v):
    t, f, p = i / FPS, i / max(1, n - 1), v['phase']
    kick = math.sin(TAU * 1.5 * t + p)
    arms = {'r': (90.0 * math.sin(TAU * 1.2 * t), 60.0 + 60.0 * math.sin(TAU * 0.9 * t + p),
                  40.0 + 40.0 * kick),
            'l': (80.0 * math.cos(TAU * 1.1 * t), 50.0 + 70.0 * math.sin(TAU * 0.8 * t + 1.0),
                  60.0 - 40.0 * kick)}
    legs = {'r': (50.0 + 50.0 * kick, 25.0 + 20.0 * math.sin(TAU * 0.7 * t), 45.0 + 40.0 * kick),
            'l': (30.0 - 40.0 * kick, 15.0 + 25.0 * math.cos(TAU * 0.6 * t), 60.0 - 30.0 * kick)}
    # Drifts to the right edge and back, then leaves the frame over the last sixth of the sequence.
    x = 0.5 + 0.42 * math.sin(TAU * f * 1.2)
    if f > 5.0 / 6.0:
        x += (f - 5.0 / 6.0) * 6.0 * 0.9
    return Pose(x=x, ground=0.94, height=0.62, yaw=720.0 * t * v['speed'] + 60.0 * p,
                roll=45.0 * math.sin(TAU * 0.45 * t + p), torso_pitch=30.0 + 30.0 * math.sin(TAU * 0.8 * t),
                torso_lean=20.0 * math.sin(TAU * 0.6 * t), arms=arms, legs=legs)


MOTIONS = {
    'walk_across': (walk_across, 120, 'x translation, leg and arm swing, three-quarter view'),
    'walk_towards': (walk_towards, 120, 'walking towards the camera: the figure grows from 0.35 to 0.85 of the image height'),
    'hop_turn': (hop_turn, 150, 'hopping on one foot while turning a full circle: up-down motion, profile views'),
    'squat': (squat, 90, 'two squats: y motion, bending, arms forward'),
    'genie': (genie, 120, 'arms waving wildly, forearms crossing the torso: occlusion'),
    'tharp': (tharp, 120, 'slow clean turn (270 degrees), arms raised, leg lifts'),
    'dance': (dance, 150, 'fast spins, rolls and bending, limbs over the torso, leaves the frame at the end'),
}
