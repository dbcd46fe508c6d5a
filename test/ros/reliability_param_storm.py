#!/usr/bin/python3
"""Parameter storm: sets random parameters (often exactly at their min or max) of ~target (default
/torso_tracker; ~config TorsoTracker or Silhouette names its cfg) through dynamic_reconfigure's set_parameters
service at ~rate (default 100 Hz) while /storm/enable is true. Publishes the number of calls made so far on
/storm/count."""
import random

import rospy
from dynamic_reconfigure.msg import BoolParameter, Config, DoubleParameter, IntParameter
from dynamic_reconfigure.srv import Reconfigure
from std_msgs.msg import Bool, UInt64


def main():
    rospy.init_node('param_storm')
    target = rospy.get_param('~target', '/torso_tracker')
    rate_hz = rospy.get_param('~rate', 100.0)
    rng = random.Random(rospy.get_param('~seed', 1))
    enabled = [False]
    rospy.Subscriber('/storm/enable', Bool, lambda m: enabled.__setitem__(0, m.data))
    count_pub = rospy.Publisher('/storm/count', UInt64, queue_size=1)
    rospy.wait_for_service(target + '/set_parameters')
    # The descriptions give every parameter's type and range.
    if rospy.get_param('~config', 'TorsoTracker') == 'Silhouette':
        from torso_tracker.cfg import SilhouetteConfig as cfg
    else:
        from torso_tracker.cfg import TorsoTrackerConfig as cfg
    params = cfg.config_description['parameters']
    # Several callers, each at rate / threads: one caller alone is limited by the service's round trip
    # on a loaded machine; concurrent callers also exercise the server's locking.
    threads = max(1, rospy.get_param('~threads', 3))
    calls = [0] * threads

    def worker(k):
        r = random.Random(rng.random())
        proxy = rospy.ServiceProxy(target + '/set_parameters', Reconfigure, persistent=True)
        rate = rospy.Rate(rate_hz / threads)
        while not rospy.is_shutdown():
            if enabled[0]:
                c = Config()
                for p in r.sample(params, r.randint(1, 3)):
                    lo, hi = cfg.min[p['name']], cfg.max[p['name']]
                    pick = r.random()
                    if p['type'] == 'bool':
                        c.bools.append(BoolParameter(p['name'], r.random() < 0.5))
                    elif p['type'] == 'int':
                        v = lo if pick < 0.3 else hi if pick < 0.6 else r.randint(lo, hi)
                        c.ints.append(IntParameter(p['name'], v))
                    else:
                        v = lo if pick < 0.3 else hi if pick < 0.6 else r.uniform(lo, hi)
                        c.doubles.append(DoubleParameter(p['name'], v))
                try:
                    proxy(c)
                    calls[k] += 1
                except (rospy.ServiceException, rospy.ROSException) as e:
                    rospy.logwarn_throttle(1.0, 'param_storm: call failed: %s', e)
                    proxy = rospy.ServiceProxy(target + '/set_parameters', Reconfigure, persistent=True)
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break

    import threading
    for k in range(threads):
        threading.Thread(target=worker, args=(k,), daemon=True).start()
    report = rospy.Rate(10)
    while not rospy.is_shutdown():
        count_pub.publish(UInt64(sum(calls)))
        try:
            report.sleep()
        except rospy.ROSInterruptException:
            break

if __name__ == '__main__':
    main()
