"""Helpers shared by the rospy test nodes (imported, not run).

Debian ships no gazebo_msgs Python module (there is no Gazebo in Debian), so
`gazebo_msgs()` generates one with genpy from the package's own definitions
in msg_defs/gazebo_msgs into a temporary folder, as catkin would (the same
generator scripts/setup.sh runs for users).
"""

import os
import subprocess
import sys
import tempfile
import threading
import time

import rospkg

# md5sums of ROS Noetic's gazebo_msgs as genpy generated them in a Noetic
# workspace: github.com/iZhuoxx/Object-Tracking-for-UAV, commit 3686cf6b,
# devel/lib/python3/dist-packages/gazebo_msgs/{msg,srv}/_*.py.
GAZEBO_MD5 = {
    "ModelState": "9330fd35f2fcd82d457e54bd54e10593",
    "ModelStates": "48c080191eb15c41858319b4d8a609c2",
    "SetModelState": "5b3ab0281d4f5445def017e3a2e4a07b",
    "GetModelState": "4c515e936d3319c9610c559c60bfc3d4",
    "SpawnModel": "9ed9c82c96abe1a00c3e8cdaeee24413",
    "DeleteModel": "9ce56b4e9e54616de25d796dc972a262",
}

def package_root():
    return rospkg.RosPack().get_path("pro_dueling")


def gazebo_msgs():
    """Generates gazebo_msgs into a temporary folder (scripts/gen_gazebo_msgs.py,
    the generator setup.sh and catkin use) and imports it; returns (msg
    module, srv module)."""
    out = tempfile.mkdtemp(prefix="pd_gazebo_msgs_")
    gen = os.path.join(package_root(), "scripts", "gen_gazebo_msgs.py")
    subprocess.run([sys.executable, gen, out], check=True, stdout=subprocess.DEVNULL)
    sys.path.insert(0, out)
    import gazebo_msgs.msg
    import gazebo_msgs.srv

    return gazebo_msgs.msg, gazebo_msgs.srv


class Inbox:
    """Keeps every message of one topic, in order, for waiting on."""

    def __init__(self):
        self.messages = []
        self._cv = threading.Condition()

    def __call__(self, msg):
        with self._cv:
            self.messages.append(msg)
            self._cv.notify_all()

    def count(self):
        with self._cv:
            return len(self.messages)

    def last(self):
        with self._cv:
            return self.messages[-1] if self.messages else None

    def wait_for(self, pred, timeout=10.0, start=0):
        """First message at index >= start satisfying pred, or None."""
        end = time.monotonic() + timeout
        with self._cv:
            i = start
            while True:
                while i < len(self.messages):
                    if pred(self.messages[i]):
                        return self.messages[i]
                    i += 1
                left = end - time.monotonic()
                if left <= 0:
                    return None
                self._cv.wait(left)


def stamp_ns(msg):
    return msg.header.stamp.secs * 1_000_000_000 + msg.header.stamp.nsecs


def wait_until(pred, timeout=10.0, period=0.02):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(period)
    return pred()


def settle(inboxes, quiet=0.5, timeout=10.0):
    """Waits until none of `inboxes` has received anything for `quiet`
    seconds (or `timeout` passes); returns whether it went quiet."""
    end = time.monotonic() + timeout
    counts = [b.count() for b in inboxes]
    since = time.monotonic()
    while time.monotonic() < end:
        time.sleep(0.05)
        now = [b.count() for b in inboxes]
        if now != counts:
            counts, since = now, time.monotonic()
        elif time.monotonic() - since >= quiet:
            return True
    return False


def front_range(scan):
    """Range of the ray straight ahead (angle 0 of the scan)."""
    i = int(round((0.0 - scan.angle_min) / scan.angle_increment))
    return scan.ranges[i]
