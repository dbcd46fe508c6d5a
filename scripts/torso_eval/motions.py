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


def _walker(i, n, v, x0, dx, yaw=50.0, ground=0.92, height=0.72):
    """Walking from x0 to x0 + dx over the sequence; yaw 50 walks right, -50 left."""
    t = i / FPS
    # A three-quarter view: in full profile the near arm covers most of the narrow torso.
    arms, legs = _gait(TAU * t / (1.1 * v['speed']) + v['phase'], abd=14.0)
    return Pose(x=x0 + dx * i / max(1, n - 1), ground=ground, height=height, yaw=yaw,
                torso_pitch=4.0, arms=arms, legs=legs)


def walk_across(i, n, v):
    return _walker(i, n, v, 0.15, 0.7)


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


# Several people (thesis 6.3.1). A scene maps (frame index, frame count, one variation per person) to
# [(pose, depth), ...] in person order (person ids 1, 2, ...); smaller depth is nearer the camera. A
# figure further back is drawn smaller and standing higher in the image.

def cross_two(i, n, vs):
    # Person 1 walks right in front, person 2 left behind it; they cross at mid-sequence.
    return [(_walker(i, n, vs[0], 0.12, 0.76, 50.0, 0.95, 0.72), 0),
            (_walker(i, n, vs[1], 0.88, -0.76, -50.0, 0.86, 0.62), 1)]


def _waver(i, v, x, ground, height):
    """Standing, waving the right arm overhead, the left at the side."""
    t = i / FPS
    wave = math.sin(TAU * 1.2 * t * v['speed'] + v['phase'])
    arms = {'r': (15.0, 135.0 + 25.0 * wave, 40.0 + 30.0 * wave), 'l': (5.0, 12.0, 15.0)}
    return Pose(x=x, ground=ground, height=height, yaw=15.0, torso_lean=-4.0 * wave, arms=arms)


def three_people(i, n, vs):
    # Person 1 walks right in front of everybody, person 2 (slower) left at the back; person 3 stands
    # between them in depth, waving. 1 passes in front of 3 at about 0.36 of the sequence, 1 and 2 cross
    # at 0.53, 2 passes behind 3 at 0.73; all three are apart (three blobs) at both ends.
    return [(_walker(i, n, vs[0], 0.08, 0.84, 50.0, 0.96, 0.70), 0),
            (_walker(i, n, vs[1], 0.92, -0.74, -50.0, 0.84, 0.58), 2),
            (_waver(i, vs[2], 0.38, 0.90, 0.64), 1)]


def _smooth(u):
    u = min(1.0, max(0.0, u))
    return u * u * (3.0 - 2.0 * u)


def _mix(a, b, u):
    """Per-limb joint angles from a (u = 0) to b (u = 1)."""
    return {side: tuple(p + (q - p) * u for p, q in zip(a[side], b[side])) for side in a}


def meet_part(i, n, vs):
    # Both walk in from the sides until 0.35 of the sequence, stop facing each other and gesture (their
    # hands touch, so the blobs merge while neither torso is covered), turn round from 0.62 and walk
    # back out from 0.70.
    f, t, out = i / max(1, n - 1), i / FPS, []
    for k, (side, ground, height) in enumerate(((1.0, 0.94, 0.70), (-1.0, 0.88, 0.64))):
        v = vs[k]
        start, meet = 0.5 - side * 0.40, 0.5 - side * 0.085
        if f < 0.35:
            x = start + (meet - start) * f / 0.35
        else:
            x = meet + (start - meet) * max(0.0, f - 0.70) / 0.30
        stand = _smooth((f - 0.35) / 0.05) * (1.0 - _smooth((f - 0.66) / 0.04))
        yaw = side * (50.0 + 25.0 * _smooth((f - 0.35) / 0.05) - 125.0 * _smooth((f - 0.62) / 0.08))
        g = math.sin(TAU * 0.8 * t * v['speed'] + v['phase'])
        gesture = ({'r': (45.0 + 25.0 * g, 15.0, 60.0 + 20.0 * g), 'l': (30.0 - 20.0 * g, 12.0, 50.0)},
                   {'r': (0.0, 4.0, 3.0), 'l': (0.0, 4.0, 3.0)})
        gait = _gait(TAU * t / (1.1 * v['speed']) + v['phase'], abd=14.0)
        arms, legs = (_mix(a, b, stand) for a, b in zip(gait, gesture))
        out.append((Pose(x=x, ground=ground, height=height, yaw=yaw, torso_pitch=4.0, arms=arms, legs=legs), k))
    return out


SCENES = {
    'cross_two': (cross_two, 120, 2, 'two walkers in opposite directions, one in front; they cross mid-sequence'),
    'three_people': (three_people, 150, 3, 'two walkers crossing, both passing a third figure standing and waving'),
    'meet_part': (meet_part, 150, 2, 'two walk up to each other, stop and gesture (blobs merge), turn and walk back'),
}
