"""Wavemaker commands from the ROS graph to the solver thread.

The subscription callbacks (executor thread) only queue what arrives; the solver thread applies the
queue before each step, so a burst of commands within one step collapses to its last accepted target
and the paddle follows it through PistonDrive's stroke-, velocity- and acceleration-limited filter."""
import collections
import threading
import time


class CommandInbox:
    def __init__(self, names, maxlen=10_000):
        self.cond = threading.Condition()
        self._queue = collections.deque(maxlen=maxlen)  # (name, value, cdr); oldest dropped past maxlen
        self.received = dict.fromkeys(names, 0)

    def put(self, name, value, cdr):
        with self.cond:
            self._queue.append((name, value, cdr))
            self.received[name] += 1
            self.cond.notify_all()

    def take(self):
        """Everything queued since the last take, in arrival order."""
        with self.cond:
            items = list(self._queue)
            self._queue.clear()
            return items

    def counts(self):
        with self.cond:
            return dict(self.received)

    def wait_after(self, counts, timeout, wake=lambda: False):
        """Wait until every wavemaker got a command after `counts` (or `wake()` holds, or the timeout):
        returns the names still without one."""
        def late():
            return [n for n, c in self.received.items() if c <= counts[n]]

        end = time.monotonic() + timeout
        with self.cond:
            # in slices, so that a signal handler's stop (seen by wake) is noticed within 0.1 s
            while not (self.cond.wait_for(lambda: not late() or wake(), min(0.1, max(0.0, end - time.monotonic())))
                       or time.monotonic() >= end):
                pass
            return late()

    def notify(self):
        with self.cond:
            self.cond.notify_all()
