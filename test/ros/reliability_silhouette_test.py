#!/usr/bin/python3
"""rostest (reliability_silhouette.test): the silhouette nodelet under a parameter storm while streaming and
resubscribing, under overload (queue_size 1), and many fast load/unload cycles of both nodelet types with traffic.
The assertions are those of reliability_nodelet.cpp's ParameterStorm* and Overload* for the tracker."""
import signal
import subprocess
import threading
import time
import unittest
import xmlrpc.client

import numpy as np
import rosgraph
import rospy
import rostest
from dynamic_reconfigure.msg import Config
from dynamic_reconfigure.srv import Reconfigure
from sensor_msgs.msg import Image
from std_msgs.msg import Bool, UInt64
from torso_tracker.msg import TorsoStamped

PKG = 'torso_tracker'


def camera_frame(stamp, w=320, h=240, x=None):
    bgr = np.full((h, w, 3), (90, 140, 60), np.uint8)
    x = w // 3 if x is None else x
    bgr[h // 4:3 * h // 4, x:x + w // 8] = (250, 250, 250)
    msg = Image(height=h, width=w, encoding='bgr8', is_bigendian=0, step=3 * w, data=bgr.tobytes())
    msg.header.stamp = stamp
    msg.header.frame_id = 'cam'
    return msg


def silhouette_frame(stamp):
    mono = np.zeros((120, 160), np.uint8)
    mono[20:110, 60:100] = 255
    mono[5:20, 72:88] = 255
    msg = Image(height=120, width=160, encoding='mono8', is_bigendian=0, step=160, data=mono.tobytes())
    msg.header.stamp = stamp
    msg.header.frame_id = 'cam'
    return msg


def manager_alive():
    try:
        uri = rosgraph.Master('/reliability_silhouette').lookupNode('/manager')
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid('/reliability_silhouette')
        return code == 1 and pid > 0
    except Exception:
        return False


def manager_subscribes(topic):
    _, subs, _ = rosgraph.Master('/reliability_silhouette').getSystemState()
    return any(t == topic and '/manager' in nodes for t, nodes in subs)


class Collector(object):
    """Stamps (and arrival order) of the messages on a topic."""

    def __init__(self, topic, kind=Image):
        self.lock = threading.Lock()
        self.stamps = []
        self.sub = rospy.Subscriber(topic, kind, self._on, queue_size=1000)

    def _on(self, msg):
        with self.lock:
            self.stamps.append(msg.header.stamp)

    def has(self, stamp):
        with self.lock:
            return stamp in self.stamps

    def count(self):
        with self.lock:
            return len(self.stamps)

    def close(self):
        self.sub.unregister()


def wait_for(cond, timeout=20.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if cond():
            return True
        time.sleep(0.01)
    return False


class ReliabilitySilhouette(unittest.TestCase):
    stamp = 1000.0

    @classmethod
    def setUpClass(cls):
        cls.cam = rospy.Publisher('/cam', Image, queue_size=100)
        cls.eager_pub = rospy.Publisher('/eager/image', Image, queue_size=10)

    def next_stamp(self, step=1.0):
        ReliabilitySilhouette.stamp += step
        return rospy.Time.from_sec(ReliabilitySilhouette.stamp)

    def send_and_receive(self, pub, make, collector, timeout=20.0):
        """Republishes fresh frames until one is answered; returns True then."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            stamp = self.next_stamp()
            pub.publish(make(stamp))
            if wait_for(lambda: collector.has(stamp), 0.5):
                return True
        return False

    def expect_good_frame_answered(self, collector, after):
        self.assertTrue(self.send_and_receive(self.cam, camera_frame, collector), 'no silhouette after ' + after)
        self.assertTrue(manager_alive(), after)

    def set_defaults(self):
        from torso_tracker.cfg import SilhouetteConfig as cfg
        rospy.wait_for_service('/silhouette/set_parameters', 10)
        set_parameters = rospy.ServiceProxy('/silhouette/set_parameters', Reconfigure)
        c = Config()
        from dynamic_reconfigure.encoding import encode_config
        c = encode_config(dict(cfg.defaults))
        set_parameters(c)

    def test_1_parameter_storm_while_streaming_and_resubscribing(self):
        calls = [0]
        rospy.Subscriber('/storm/count', UInt64, lambda m: calls.__setitem__(0, m.data))
        control = rospy.Publisher('/storm/enable', Bool, queue_size=1, latch=True)
        eager = Collector('/eager/torso', TorsoStamped)
        out = Collector('/silhouette')
        self.assertTrue(wait_for(lambda: self.cam.get_num_connections() > 0), 'the nodelet did not subscribe')
        self.assertTrue(wait_for(lambda: self.eager_pub.get_num_connections() > 0))
        control.publish(Bool(True))
        self.assertTrue(wait_for(lambda: calls[0] > 0), 'the storm node did not start')
        calls0 = calls[0]
        t0 = time.time()
        sent = cycles = 0
        while time.time() - t0 < 15.0:
            self.cam.publish(camera_frame(self.next_stamp(0.001), x=40 + sent % 200))
            sent += 1
            if sent % 20 == 0:
                self.eager_pub.publish(silhouette_frame(self.next_stamp(0.001)))
            if sent % 200 == 0:  # unsubscribe / resubscribe the lazy nodelet's output
                out.close()
                self.assertTrue(wait_for(lambda: not manager_subscribes('/cam'), 10.0), 'still subscribed to /cam')
                out = Collector('/silhouette')
                self.assertTrue(wait_for(lambda: manager_subscribes('/cam'), 10.0), 'did not resubscribe /cam')
                cycles += 1
            time.sleep(0.002)
        elapsed = time.time() - t0
        control.publish(Bool(False))
        storm_calls = calls[0] - calls0
        print('storm (silhouette): %d parameter sets in %.1f s (%.0f Hz), %d frames sent, %d resubscribe cycles, '
              '%d answers (last subscription), %d answers (eager instance)' %
              (storm_calls, elapsed, storm_calls / elapsed, sent, cycles, out.count(), eager.count()))
        self.assertTrue(manager_alive())
        # A count, not a rate (see reliability_nodelet.cpp).
        self.assertGreaterEqual(storm_calls, 200, 'too few parameter sets to test')
        self.assertGreaterEqual(cycles, 3)
        self.assertGreater(eager.count(), 0, 'the other nodelet stopped answering during the storm')
        time.sleep(0.3)  # the last storm call in flight
        self.set_defaults()
        self.expect_good_frame_answered(out, 'the parameter storm')
        self.assertTrue(self.send_and_receive(self.eager_pub, silhouette_frame, eager), 'the eager instance stopped')
        out.close()
        eager.close()

    def test_2_overload_keeps_the_queue_bounded_and_recovers(self):
        out = Collector('/silhouette')
        self.assertTrue(self.send_and_receive(self.cam, lambda s: camera_frame(s, 640, 480), out))
        burst = 400
        frames = [camera_frame(self.next_stamp(0.001), 640, 480, x=50 + i % 400) for i in range(burst)]
        before = out.count()
        for f in frames:
            self.cam.publish(f)
        # The latest frame is processed; then the nodelet goes quiet (nothing left queued).
        self.assertTrue(wait_for(lambda: out.has(frames[-1].header.stamp), 60.0), 'the last frame was never processed')
        last = -1
        while out.count() != last:
            last = out.count()
            time.sleep(1.0)
        processed = out.count() - before
        print('overload (silhouette): %d frames published, %d processed' % (burst, processed))
        # Queue bounded, counted by what the nodelet did, not by when answers reached this process: frames the
        # nodelet skipped are never answered, however long we wait (an unbounded queue answers all of them).
        self.assertLess(processed, burst, 'not an overload, or the queue is not bounded: every frame was processed')
        self.expect_good_frame_answered(out, 'the overload burst')
        out.close()

    def test_3_many_fast_load_unload_cycles_with_traffic(self):
        # `nodelet load` processes (Debian's nodelet has no Python service classes): each loads through the
        # manager's load_nodelet service and unloads through unload_nodelet on SIGINT, as roslaunch does.
        pubs = dict(sil=rospy.Publisher('/cycle/cam', Image, queue_size=10),
                    trk=rospy.Publisher('/cycle/image', Image, queue_size=10))
        stop = threading.Event()

        def stream():  # frames all the time, also while a nodelet is being loaded or unloaded
            i = 0
            while not stop.is_set():
                s = rospy.Time.from_sec(5000.0 + i * 0.001)
                pubs['sil'].publish(camera_frame(s))
                pubs['trk'].publish(silhouette_frame(s))
                i += 1
                time.sleep(0.003)
        streamer = threading.Thread(target=stream)
        streamer.start()
        sil_out = Collector('/cycle/silhouette')
        trk_out = Collector('/cycle/torso', TorsoStamped)
        loader = '/usr/lib/nodelet/nodelet'
        cycles, answered, codes = 10, 0, []
        try:
            for k in range(cycles):
                n1, n2 = sil_out.count(), trk_out.count()
                procs = [subprocess.Popen([loader, 'load', 'torso_tracker/silhouette', 'manager', '__name:=cycle_sil',
                                           'image:=/cycle/cam', 'silhouette:=/cycle/silhouette']),
                         subprocess.Popen([loader, 'load', 'torso_tracker/torso_tracker', 'manager',
                                           '__name:=cycle_trk', 'image:=/cycle/image', 'torso:=/cycle/torso'])]
                if wait_for(lambda: sil_out.count() > n1 and trk_out.count() > n2, 30.0):
                    answered += 1
                for p in procs:
                    p.send_signal(signal.SIGINT)
                for p in procs:
                    try:
                        codes.append(p.wait(timeout=30))
                    except subprocess.TimeoutExpired:
                        p.kill()
                        codes.append('hung')
                self.assertTrue(manager_alive(), 'the manager died in cycle %d' % k)
        finally:
            stop.set()
            streamer.join()
        print('load/unload: %d cycles of both nodelets with traffic, %d answered by both, loader exits %s, '
              'manager alive' % (cycles, answered, sorted(set(map(str, codes)))))
        self.assertEqual(answered, cycles, 'a loaded nodelet did not answer')
        self.assertNotIn('hung', codes)
        # The nodelets that stay are unharmed.
        out = Collector('/silhouette')
        self.expect_good_frame_answered(out, 'the load/unload cycles')
        out.close()


if __name__ == '__main__':
    rospy.init_node('reliability_silhouette', anonymous=False)
    rostest.rosrun(PKG, 'reliability_silhouette', ReliabilitySilhouette)
