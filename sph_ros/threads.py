"""The Numba thread count of a live run, chosen while it runs.

Two spinning OpenMP threads step the default scene 1.4-1.65x faster than one on an idle 2-core
machine, and collapse to a quarter or a twentieth of one thread's speed as soon as another process
wants a core (docs/performance.md, "Threads under load"); one thread degrades in proportion. No
count chosen at start stays right on a shared machine, so a run that was not given one (`--threads`
or NUMBA_NUM_THREADS) tries each candidate count for a few steps every few seconds of wall time and
keeps the fastest. The pair loops' sums do not depend on the thread count (core/neighbours.py: the
tiles fix the order of every sum), so switching changes no result, only the speed.
"""
import math
import os
import statistics
import time

import numba


class ThreadTuner:
    """Call `after_step(seconds)` after every solver step with its wall time; the tuner sets Numba's
    thread count (numba.set_num_threads, in the calling thread) to the candidate whose steps took the
    least time on average in the last trial (the mean, not the median: a collapse of spinning threads
    comes in bursts, and the bursts are the cost). A trial runs up to `trial_steps` steps per candidate
    (the first step after a switch is not counted: the threads wake up) every `every` seconds of wall
    time, the count in use first; a challenger is dropped as soon as its steps have taken longer than
    the whole window of the best so far, so a trial costs at most about one window more than no trial."""

    def __init__(self, every=5.0, trial_steps=40, choices=None):
        top = numba.config.NUMBA_NUM_THREADS
        self.choices = tuple(choices or sorted({1, top}))
        self.every, self.trial_steps = float(every), int(trial_steps)
        self.current = numba.get_num_threads()
        self.next_trial = 0.0  # the first trial starts with the first step after the compile
        self.queue, self.times, self.results = [], [], {}
        self.steps_at = {n: 0 for n in self.choices}  # steps taken with each count, for the summary
        self.trials = 0

    @staticmethod
    def wanted():
        """Tune only where nobody chose a count and there is more than one to choose from."""
        return "NUMBA_NUM_THREADS" not in os.environ and numba.config.NUMBA_NUM_THREADS > 1

    def _use(self, n):
        numba.set_num_threads(n)
        self.current = n

    def _next_candidate(self):
        self.times = []
        if self.queue:
            self._use(self.queue[0])
            return
        self._use(min(self.results, key=self.results.get))
        self.trials += 1
        self.next_trial = time.perf_counter() + self.every

    def after_step(self, seconds):
        self.steps_at[self.current] = self.steps_at.get(self.current, 0) + 1
        if not self.queue:
            if time.perf_counter() >= self.next_trial:
                self.queue = sorted(self.choices, key=lambda n: n != self.current)  # the count in use first
                self.results = {}
                self._next_candidate()
            return
        self.times.append(seconds)
        counted = self.times[1:]
        best = min(self.results.values(), default=math.inf)
        if sum(counted) > best * self.trial_steps:  # already slower than the best's whole window
            self.results[self.queue.pop(0)] = sum(counted) / len(counted)
            self._next_candidate()
        elif len(counted) >= self.trial_steps:
            self.results[self.queue.pop(0)] = statistics.fmean(counted)
            self._next_candidate()

    def summary(self):
        """Steps taken with each thread count, the count in use, and the last trial's mean step (s); a
        challenger dropped early has the mean of the steps it took."""
        return {"tuned": True, "in_use": self.current, "trials": self.trials,
                "steps_by_threads": {str(n): k for n, k in self.steps_at.items()},
                "last_trial_mean_step_s": {str(n): t for n, t in self.results.items()}}
