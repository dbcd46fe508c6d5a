#!/usr/bin/python3
"""Soak of torso_tracker: N frames through track_bag and through the nodelet in a manager.

Every input frame must be processed or counted as dropped (the counts add up), and the resident memory of
the process must stay flat. Every 97th frame has an unsupported encoding (must be dropped), every 50th has
no figure (must still be answered). Optionally LeakSanitizer on track_bag; the nodelet manager always runs under LeakSanitizer.

  reliability_soak.py --frames 100000 --work DIR --junit FILE.xml [--lsan-frames 2000] [--skip-bag|--skip-nodelet]

Needs a sourced devel space (track_bag, the nodelet plugin, rosmaster). Prints a summary and writes JUnit XML
and DIR/soak.json. Exit 0 when every check passed.
"""
import argparse
import glob
import json
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from xml.sax.saxutils import escape, quoteattr

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bag_test_utils  # noqa: E402  (figure drawing shared with the other ROS tests)

BAD_EVERY = 97
EMPTY_EVERY = 50
W, H = 160, 120


def frame_kind(i):
    if i % BAD_EVERY == BAD_EVERY - 1:
        return 'bad'
    if i % EMPTY_EVERY == EMPTY_EVERY - 1:
        return 'empty'
    return 'figure'


def expected_counts(n):
    bad = sum(1 for i in range(n) if frame_kind(i) == 'bad')
    return n - bad, bad


def frame_bytes():
    figures = [bag_test_utils.figure(W, H, dx=d).tobytes() for d in range(-20, 20)]
    empty = np.zeros((H, W), np.uint8).tobytes()
    return figures, empty


def make_image(i, figures, empty, stamp):
    from sensor_msgs.msg import Image
    msg = Image()
    msg.header.seq = i
    msg.header.stamp = stamp
    msg.header.frame_id = 'soak_cam'
    msg.height, msg.width, msg.step = H, W, W
    kind = frame_kind(i)
    msg.encoding = '32FC1' if kind == 'bad' else 'mono8'
    msg.data = empty if kind == 'empty' else figures[i % len(figures)]
    return msg


def rss_kb(pid):
    try:
        with open('/proc/%d/status' % pid) as f:
            for line in f:
                if line.startswith('VmRSS:'):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


class RssSampler(threading.Thread):
    """Samples a process's VmRSS with a progress value (0..1) given by `progress()`."""

    def __init__(self, pid, progress, period=0.02):
        super().__init__(daemon=True)
        self.pid, self.progress, self.period = pid, progress, period
        self.samples = []  # (seconds, progress, rss_kb)
        self.stop = threading.Event()
        self.t0 = time.time()

    def run(self):
        while not self.stop.is_set():
            r = rss_kb(self.pid)
            if r is None:
                break
            self.samples.append((time.time() - self.t0, self.progress(), r))
            self.stop.wait(self.period)

    def verdict(self):
        """Flat: median RSS over the last 10% of progress vs. the median at 20-30% (after warm-up)."""
        def median(lo, hi):
            v = sorted(r for _, p, r in self.samples if lo <= p <= hi)
            return v[len(v) // 2] if v else None
        early, late = median(0.2, 0.3), median(0.9, 1.0)
        peak = max((r for _, _, r in self.samples), default=None)
        if early is None or late is None:
            return False, dict(samples=len(self.samples), early_kb=early, late_kb=late, peak_kb=peak,
                               note='too few RSS samples')
        growth = late - early
        limit = max(8 * 1024, early // 20)  # 8 MB or 5 %
        return growth <= limit, dict(samples=len(self.samples), early_kb=early, late_kb=late, peak_kb=peak,
                                     growth_kb=growth, limit_kb=limit)


def write_bag(path, n):
    import rosbag
    import rospy
    figures, empty = frame_bytes()
    t0 = rospy.Time(1600000000)
    tmp = path + '.tmp'
    with rosbag.Bag(tmp, 'w', compression=rosbag.Compression.LZ4) as bag:
        for i in range(n):
            stamp = t0 + rospy.Duration(0, i * 10000000)  # 100 Hz
            bag.write('/silhouette', make_image(i, figures, empty, stamp), stamp)
    os.rename(tmp, path)


def soak_bag(n, work, results):
    bag = os.path.join(work, 'soak_%d.bag' % n)
    out = os.path.join(work, 'soak_%d_out.bag' % n)
    t = time.time()
    if not os.path.exists(bag):
        write_bag(bag, n)
    print('soak: input bag %s (%d frames, %.0f s to write)' % (bag, n, time.time() - t), flush=True)
    proc = subprocess.Popen(['rosrun', 'torso_tracker', 'track_bag', '--input', bag, '--output', out, '--quiet'],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # rosrun execs the binary: proc.pid is track_bag. Progress: elapsed time / expected (unknown): use output size.
    start = time.time()
    sampler = RssSampler(proc.pid, lambda: 0.0)
    sizes = []

    def progress():
        # track_bag's output grows linearly with the frames processed; it is written to a temporary file
        # beside it (.NAME.XXXXXX) and renamed at the end.
        s = 0
        for f in [out] + glob.glob(os.path.join(os.path.dirname(out), '.' + os.path.basename(out) + '.*')):
            try:
                s = max(s, os.path.getsize(f))
            except OSError:
                pass
        sizes.append(s)
        return s
    sampler.progress = progress
    sampler.start()
    stdout, stderr = proc.communicate()
    sampler.stop.set()
    sampler.join()
    seconds = time.time() - start
    final = max((p for _, p, _ in sampler.samples), default=1) or 1
    sampler.samples = [(t, p / final, r) for t, p, r in sampler.samples]
    counts = {k: int(v) for k, v in re.findall(r'frames (in|out|dropped):\s+(\d+)', stdout)}
    good, bad = expected_counts(n)
    ok_counts = (proc.returncode == 0 and counts.get('in') == n and counts.get('out') == good and
                 counts.get('dropped') == bad and counts['in'] == counts['out'] + counts['dropped'])
    written = None
    if proc.returncode == 0:
        import rosbag
        with rosbag.Bag(out) as b:
            written = b.get_message_count('/torso')
        ok_counts = ok_counts and written == good
    ok_rss, rss = sampler.verdict()
    detail = dict(frames=n, seconds=round(seconds, 1), fps=round(n / seconds, 1), counts=counts,
                  expected_out=good, expected_dropped=bad, torso_written=written, rss=rss,
                  returncode=proc.returncode)
    print('soak track_bag: %s' % json.dumps(detail), flush=True)
    if proc.returncode != 0:
        print(stdout, stderr[-2000:])
    results.append(('soak_track_bag_counts', ok_counts, detail, seconds))
    results.append(('soak_track_bag_rss_flat', ok_rss, rss, 0.0))
    try:
        os.remove(out)
    except OSError:
        pass


def interrupt(proc, timeout):
    """SIGINT (a ROS process shuts down cleanly on it), then kill if it has not exited within timeout s."""
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def free_port():
    s = socket.socket()
    s.bind(('localhost', 0))
    port = s.getsockname()[1]
    s.close()
    return port


def soak_nodelet(n, work, results, window=20):
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOME=os.path.join(work, 'ros_home'))
    os.environ.update(ROS_MASTER_URI=env['ROS_MASTER_URI'], ROS_HOME=env['ROS_HOME'])
    procs = []
    log_path = os.path.join(work, 'soak_manager.log')
    manager_log = open(log_path, 'w')
    try:
        procs.append(subprocess.Popen(['rosmaster', '--core', '-p', str(port)], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        import rospy
        from torso_tracker.msg import TorsoStamped
        from sensor_msgs.msg import Image
        deadline = time.time() + 30
        while True:
            try:
                import rosgraph
                rosgraph.Master('/soak').getPid()
                break
            except Exception:
                if time.time() > deadline:
                    raise RuntimeError('rosmaster did not start')
                time.sleep(0.1)
        rospy.set_param('/soak_tracker/queue_size', 100)
        rospy.set_param('/soak_tracker/lazy', True)
        manager = subprocess.Popen(['/usr/lib/nodelet/nodelet', 'manager', '__name:=soak_manager'], env=lsan_env(env),
                                   stdout=manager_log, stderr=subprocess.STDOUT)
        procs.append(manager)
        loader = subprocess.Popen(['/usr/lib/nodelet/nodelet', 'load', 'torso_tracker/torso_tracker', 'soak_manager',
                                   '__name:=soak_tracker', 'image:=/soak/image', 'torso:=/soak/torso',
                                   'debug_image:=/soak/debug_image'], env=env,
                                  stdout=manager_log, stderr=subprocess.STDOUT)
        procs.append(loader)
        rospy.init_node('soak_driver', disable_signals=True)
        figures, empty = frame_bytes()
        index_of = {}
        cond = threading.Condition()
        state = dict(last=-1, answered=0, answered_bad=0)
        kinds = [frame_kind(i) for i in range(n)]

        def on_torso(msg):
            i = index_of.get(msg.header.stamp.to_nsec())
            with cond:
                state['answered'] += 1
                if i is not None:
                    if kinds[i] == 'bad':
                        state['answered_bad'] += 1
                    state['last'] = max(state['last'], i)
                cond.notify_all()

        sub = rospy.Subscriber('/soak/torso', TorsoStamped, on_torso, queue_size=1000)
        pub = rospy.Publisher('/soak/image', Image, queue_size=1000)
        deadline = time.time() + 60
        while pub.get_num_connections() == 0 or sub.get_num_connections() == 0:
            if time.time() > deadline:
                raise RuntimeError('the nodelet did not connect (see %s)' % log_path)
            time.sleep(0.05)
        # Warm-up frames (stamped before the soak's) until one is answered: the first answers can be lost
        # while the output connection is set up. They are counted by the nodelet, so they are counted here.
        warm = 0
        while True:
            w = make_image(0, figures, empty, rospy.Time(1600000000 + warm))
            pub.publish(w)
            warm += 1
            with cond:
                if cond.wait_for(lambda: state['answered'] > 0, timeout=0.5):
                    break
            if warm > 100:
                raise RuntimeError('no answer to the warm-up frames')
        with cond:
            cond.wait_for(lambda: False, timeout=0.5)  # let late warm-up answers arrive
            warm_answered = state['answered']
        t0 = rospy.Time(1700000000)
        sent = [0]
        sampler = RssSampler(manager.pid, lambda: sent[0] / float(n))
        sampler.start()
        start = time.time()
        stalled = False
        for i in range(n):
            stamp = t0 + rospy.Duration(0, i * 1000000)
            index_of[stamp.to_nsec()] = i
            pub.publish(make_image(i, figures, empty, stamp))
            sent[0] = i + 1
            with cond:
                # In order (one subscription, FIFO): an answer to i means everything before i was handled.
                if not cond.wait_for(lambda: i - state['last'] <= window, timeout=30):
                    stalled = True
                    break
        last_good = max(i for i in range(n) if kinds[i] != 'bad')
        with cond:
            cond.wait_for(lambda: state['last'] >= last_good, timeout=30)
        seconds = time.time() - start
        sampler.stop.set()
        sampler.join()
        # Unload (SIGINT to the loader): the nodelet's destructor logs its counters.
        interrupt(loader, 20)
        manager_alive = manager.poll() is None
        # The manager's stdout is buffered: read its log after it exits (SIGINT; LeakSanitizer runs at exit).
        interrupt(manager, 30)
        manager_log.flush()
        with open(log_path) as f:
            text = f.read()
        m = re.findall(r'frames in (\d+), out (\d+), dropped (\d+)', text)
        counts = dict(zip(('in', 'out', 'dropped'), map(int, m[-1]))) if m else {}
        leaks = re.findall(r'SUMMARY: LeakSanitizer: ([^\n]*)', text)
        results.append(('lsan_nodelet_manager_no_leak', not leaks and manager.returncode != 23,
                         dict(returncode=manager.returncode, leaks=leaks, log=log_path), 0.0))
        good, bad = expected_counts(n)
        answered = state['answered'] - warm_answered
        ok_counts = (not stalled and answered == good and state['answered_bad'] == 0 and
                     counts.get('out') == state['answered'] and counts.get('dropped') == bad and
                     counts.get('in') == counts.get('out', 0) + bad and counts.get('in', 0) - warm <= n and
                     manager_alive)
        ok_rss, rss = sampler.verdict()
        detail = dict(frames=n, seconds=round(seconds, 1), fps=round(n / seconds, 1), answered=answered, warmup_sent=warm,
                      warmup_answered=warm_answered,
                      answered_bad=state['answered_bad'], expected_out=good, expected_dropped=bad,
                      nodelet_counters=counts, stalled=stalled, manager_alive=manager_alive, rss=rss)
        print('soak nodelet: %s' % json.dumps(detail), flush=True)
        results.append(('soak_nodelet_counts', ok_counts, detail, seconds))
        results.append(('soak_nodelet_rss_flat', ok_rss, rss, 0.0))
        rospy.signal_shutdown('soak done')
    except Exception as e:  # reported as a failed case
        results.append(('soak_nodelet_counts', False, dict(error=repr(e)), 0.0))
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                interrupt(p, 10)
        manager_log.close()


LSAN = '/usr/lib/x86_64-linux-gnu/liblsan.so.0'


def lsan_env(env):
    # LeakSanitizer preloaded into the unmodified binary (valgrind 3.19 cannot run it: libhwy, loaded
    # through OpenCV, executes rdtscp in a static initialiser and valgrind raises SIGILL).
    return dict(env, LD_PRELOAD=LSAN, LSAN_OPTIONS='exitcode=23:report_objects=1')


def lsan_track_bag(n, work, results):
    bag = os.path.join(work, 'soak_%d.bag' % n)
    if not os.path.exists(bag):
        write_bag(bag, n)
    exe = next((os.path.join(d, 'lib/torso_tracker/track_bag') for d in os.environ.get('CMAKE_PREFIX_PATH', '').split(':')
                if d and os.path.exists(os.path.join(d, 'lib/torso_tracker/track_bag'))), 'track_bag')
    start = time.time()
    proc = subprocess.run([exe, '--input', bag, '--output', os.path.join(work, 'lsan_out.bag'), '--quiet'],
                          capture_output=True, text=True, env=lsan_env(os.environ))
    seconds = time.time() - start
    leaks = re.findall(r'SUMMARY: LeakSanitizer: ([^\n]*)', proc.stderr)
    counts = {k: int(v) for k, v in re.findall(r'frames (in|out|dropped):\s+(\d+)', proc.stdout)}
    ok = proc.returncode == 0 and not leaks and counts.get('in') == n
    detail = dict(frames=n, seconds=round(seconds, 1), returncode=proc.returncode, leaks=leaks, counts=counts,
                  stderr_tail=proc.stderr[-1500:] if not ok else '')
    print('lsan track_bag: %s' % json.dumps(detail), flush=True)
    results.append(('lsan_track_bag_no_leak', ok, detail, seconds))


def write_junit(path, results):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    failures = sum(1 for _, ok, _, _ in results if not ok)
    with open(path, 'w') as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write('<testsuite name="soak" tests="%d" failures="%d">\n' % (len(results), failures))
        for name, ok, detail, seconds in results:
            f.write('  <testcase classname="soak" name=%s time="%.1f">' % (quoteattr(name), seconds))
            if not ok:
                f.write('<failure message=%s/>' % quoteattr(json.dumps(detail)))
            f.write('<system-out>%s</system-out></testcase>\n' % escape(json.dumps(detail)))
        f.write('</testsuite>\n')


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--frames', type=int, default=100000)
    ap.add_argument('--work', required=True)
    ap.add_argument('--junit', required=True)
    ap.add_argument('--lsan-frames', type=int, default=0)
    ap.add_argument('--skip-bag', action='store_true')
    ap.add_argument('--skip-nodelet', action='store_true')
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    results = []
    if not args.skip_bag:
        soak_bag(args.frames, args.work, results)
    if args.lsan_frames > 0:
        lsan_track_bag(args.lsan_frames, args.work, results)
    if not args.skip_nodelet:
        soak_nodelet(args.frames, args.work, results)
    write_junit(args.junit, results)
    with open(os.path.join(args.work, 'soak.json'), 'w') as f:
        json.dump([dict(name=n, ok=ok, detail=d) for n, ok, d, _ in results], f, indent=1)
    failed = [n for n, ok, _, _ in results if not ok]
    print('soak: %d checks, %d failed%s' % (len(results), len(failed), (': ' + ', '.join(failed)) if failed else ''))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
