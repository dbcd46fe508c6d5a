#!/usr/bin/python3
"""Memory high-water mark after one huge frame (issue 19), offline (track_bag) and in the nodelet.

Steady state: the resident memory (VmRSS) after NORMAL 320x240 frames. Then the huge frames (8000x3000, then
3000x8000, a figure filling each), then NORMAL more normal frames: the resident memory must be at most 2x the
steady state.
(Before issue 19 the work buffers kept the huge frame's size and glibc kept the pages it freed: track_bag
held ~211 MB, the nodelet manager went from 70 to 244 MB.)

  memory_high_water.py --work DIR --junit FILE.xml [--skip-bag|--skip-nodelet]

Needs a sourced devel space. Prints the figures and writes JUnit XML. Exit 0 when every check passed.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import threading
import time

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bag_test_utils  # noqa: E402
from reliability_soak import free_port, interrupt, rss_kb, write_junit  # noqa: E402

NORMAL = 100
HUGE = [(3000, 8000), (8000, 3000)]  # rows, columns


def normal_frame(i):
    return bag_test_utils.figure(320, 240, dx=i % 40 - 20)


def huge_frames():
    return [cv2.resize(bag_test_utils.figure(160, 120), (c, r), interpolation=cv2.INTER_NEAREST) for r, c in HUGE]


def write_bag(path, with_huge):
    import rosbag
    import rospy
    t0 = rospy.Time(1600000000)
    frames = [normal_frame(i) for i in range(NORMAL)] + (huge_frames() if with_huge else [normal_frame(0)] * len(HUGE)) + \
        [normal_frame(i) for i in range(NORMAL)]
    with rosbag.Bag(path, 'w') as bag:
        for i, mono in enumerate(frames):
            stamp = t0 + rospy.Duration(0, i * 33000000)
            bag.write('/silhouette', bag_test_utils.image_msg(mono, stamp, seq=i), stamp)


def track_bag_rss(bag, out):
    """track_bag's own VmRSS at the end of the run (its summary); else (an older build) the last sampled one."""
    proc = subprocess.Popen(['rosrun', 'torso_tracker', 'track_bag', '--input', bag, '--output', out, '--quiet'],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    samples = []
    done = threading.Event()

    def sample():
        while not done.is_set():
            v = rss_kb(proc.pid)
            if v:
                samples.append(v)
            time.sleep(0.005)
    sampler = threading.Thread(target=sample)
    sampler.start()
    stdout, stderr = proc.communicate(timeout=600)
    done.set()
    sampler.join()
    m = re.search(r'memory:\s+VmRSS (\d+) kB \(peak VmHWM (\d+) kB\)', stdout)
    frames = re.search(r'frames out:\s+(\d+)', stdout)
    return dict(returncode=proc.returncode, rss_kb=int(m.group(1)) if m else (samples[-1] if samples else None),
                hwm_kb=int(m.group(2)) if m else (max(samples) if samples else None),
                from_summary=bool(m), frames_out=int(frames.group(1)) if frames else None, stderr=stderr[-500:])


def check_track_bag(work, results):
    steady_bag, huge_bag = os.path.join(work, 'steady.bag'), os.path.join(work, 'huge.bag')
    write_bag(steady_bag, False)
    write_bag(huge_bag, True)
    steady = track_bag_rss(steady_bag, os.path.join(work, 'steady_out.bag'))
    after = track_bag_rss(huge_bag, os.path.join(work, 'huge_out.bag'))
    ok = (steady['returncode'] == 0 and after['returncode'] == 0 and steady['rss_kb'] and after['rss_kb'] and
          after['frames_out'] == 2 * NORMAL + len(HUGE) and after['rss_kb'] <= 2 * steady['rss_kb'])
    detail = dict(steady=steady, after_huge=after)
    print('track_bag: steady VmRSS %s kB, after the huge frames and %d normal ones %s kB (peak %s kB)%s' %
          (steady['rss_kb'], NORMAL, after['rss_kb'], after['hwm_kb'],
           '' if after['from_summary'] else ' (sampled: no memory line in the summary)'), flush=True)
    results.append(('track_bag_rss_after_huge_frames_at_most_twice_the_steady_state', bool(ok), detail, 0.0))


def publish_and_wait(pub, cond, state, mono, stamp, timeout=60):
    from bag_test_utils import image_msg
    key = stamp.to_nsec()
    pub.publish(image_msg(mono, stamp, seq=0))
    with cond:
        return cond.wait_for(lambda: key in state['answered'], timeout=timeout)


def check_nodelet(work, results):
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOME=os.path.join(work, 'ros_home'))
    os.environ.update(ROS_MASTER_URI=env['ROS_MASTER_URI'], ROS_HOME=env['ROS_HOME'])
    procs = []
    log = open(os.path.join(work, 'manager.log'), 'w')
    name = 'nodelet_rss_after_huge_frames_at_most_twice_the_steady_state'
    try:
        procs.append(subprocess.Popen(['rosmaster', '--core', '-p', str(port)], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        import rosgraph
        import rospy
        from sensor_msgs.msg import Image
        from torso_tracker.msg import TorsoStamped
        deadline = time.time() + 30
        while True:
            try:
                rosgraph.Master('/mem').getPid()
                break
            except Exception:
                if time.time() > deadline:
                    raise RuntimeError('rosmaster did not start')
                time.sleep(0.1)
        manager = subprocess.Popen(['/usr/lib/nodelet/nodelet', 'manager', '__name:=mem_manager'], env=env,
                                   stdout=log, stderr=subprocess.STDOUT)
        procs.append(manager)
        procs.append(subprocess.Popen(['/usr/lib/nodelet/nodelet', 'load', 'torso_tracker/torso_tracker', 'mem_manager',
                                       '__name:=mem_tracker', 'image:=/mem/image', 'torso:=/mem/torso'], env=env,
                                      stdout=log, stderr=subprocess.STDOUT))
        rospy.init_node('mem_driver', disable_signals=True)
        cond = threading.Condition()
        state = dict(answered=set())

        def on_torso(msg):
            with cond:
                state['answered'].add(msg.header.stamp.to_nsec())
                cond.notify_all()

        sub = rospy.Subscriber('/mem/torso', TorsoStamped, on_torso, queue_size=10)
        pub = rospy.Publisher('/mem/image', Image, queue_size=10)
        deadline = time.time() + 60
        while pub.get_num_connections() == 0 or sub.get_num_connections() == 0:
            if time.time() > deadline:
                raise RuntimeError('the nodelet did not connect')
            time.sleep(0.05)
        t = [1600000000.0]

        def send(mono):
            t[0] += 0.033
            return publish_and_wait(pub, cond, state, mono, rospy.Time.from_sec(t[0]))

        # Warm-up until answered (the first answers can be lost while the output connection is set up).
        for _ in range(100):
            if send(normal_frame(0)):
                break
        answered = sum(send(normal_frame(i)) for i in range(NORMAL))
        steady = rss_kb(manager.pid)
        huge_answered = all([send(m) for m in huge_frames()])
        peak = rss_kb(manager.pid)
        answered += sum(send(normal_frame(i)) for i in range(NORMAL))
        after = rss_kb(manager.pid)
        ok = answered == 2 * NORMAL and huge_answered and steady and after and after <= 2 * steady
        detail = dict(steady_kb=steady, after_huge_kb=peak, after_kb=after, answered=answered,
                      huge_answered=huge_answered)
        print('nodelet manager: steady VmRSS %s kB, %s kB after the huge frames, %s kB after %d normal ones' %
              (steady, peak, after, NORMAL), flush=True)
        results.append((name, bool(ok), detail, 0.0))
        rospy.signal_shutdown('done')
    except Exception as e:
        results.append((name, False, dict(error=repr(e)), 0.0))
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                interrupt(p, 10)
        log.close()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--work', required=True)
    ap.add_argument('--junit', required=True)
    ap.add_argument('--skip-bag', action='store_true')
    ap.add_argument('--skip-nodelet', action='store_true')
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    results = []
    if not args.skip_bag:
        check_track_bag(args.work, results)
    if not args.skip_nodelet:
        check_nodelet(args.work, results)
    write_junit(args.junit, results)
    failed = [n for n, ok, _, _ in results if not ok]
    for n, ok, d, _ in results:
        if not ok:
            print('FAILED %s: %s' % (n, json.dumps(d)))
    print('memory: %d checks, %d failed' % (len(results), len(failed)))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
