#!/usr/bin/python3
"""Run track_bag and sample its resident set size against the frame count it reports on stderr.

  rss_track_bag.py --json OUT.json -- /path/track_bag --input BIG.bag --output /tmp/o.bag

Every progress line of track_bag ("track_bag: N/M frames") is paired with /proc/PID/status VmRSS; the
result has the peak (VmHWM), the RSS at the first sample at or after 1,000 frames and at the last sample,
the growth between them, and track_bag's own summary (fps).
"""
import argparse
import json
import re
import subprocess
import sys
import threading
import time


def status(pid):
    out = {}
    try:
        with open('/proc/%d/status' % pid) as f:
            for line in f:
                k, _, v = line.partition(':')
                if k in ('VmRSS', 'VmHWM'):
                    out[k] = int(v.split()[0])
    except OSError:
        pass
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--json', required=True)
    ap.add_argument('cmd', nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.cmd[1:] if a.cmd and a.cmd[0] == '--' else a.cmd
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    samples, hwm = [], [0]
    stdout = []
    threading.Thread(target=lambda: stdout.extend(p.stdout.read().decode().splitlines()), daemon=True).start()
    buf = b''
    while True:
        ch = p.stderr.read(1)
        if not ch:
            break
        if ch in (b'\r', b'\n'):
            m = re.search(rb'(\d+)/(\d+) frames', buf)
            if m:
                s = status(p.pid)
                if 'VmRSS' in s:
                    samples.append((int(m.group(1)), s['VmRSS']))
                    hwm[0] = max(hwm[0], s.get('VmHWM', 0))
            buf = b''
        else:
            buf += ch
    # VmHWM of the finished process: read via wait4's rusage (ru_maxrss, kB).
    _, rc, ru = os_wait(p)
    time.sleep(0.1)
    summary = '\n'.join(stdout)
    fps = re.search(r'fps:\s+([\d.]+)', summary)
    first = next(((n, r) for n, r in samples if n >= 1000), samples[0] if samples else (0, 0))
    last = samples[-1] if samples else (0, 0)
    res = {'cmd': ' '.join(cmd), 'exit': rc, 'peak_rss_kb': max(hwm[0], ru), 'ru_maxrss_kb': ru,
           'rss_at_1000_frames': {'frames': first[0], 'kb': first[1]},
           'rss_last': {'frames': last[0], 'kb': last[1]}, 'growth_kb': last[1] - first[1],
           'fps': float(fps.group(1)) if fps else None, 'samples': samples, 'summary': summary}
    with open(a.json, 'w') as f:
        json.dump(res, f, indent=1)
    print(summary)
    print('peak RSS %d kB; RSS at %d frames %d kB, at %d frames %d kB, growth %+d kB' % (
        res['peak_rss_kb'], first[0], first[1], last[0], last[1], res['growth_kb']))
    sys.exit(rc)


def os_wait(p):
    import os
    pid, st, ru = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(st)
    return pid, p.returncode, ru.ru_maxrss


if __name__ == '__main__':
    main()
