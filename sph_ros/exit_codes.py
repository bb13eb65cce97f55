"""Exit codes of `sph-ros run` (and of anything that ends with a run's verdict), listed in the README."""

STABLE = 0  # the run reached its end time and every guard held
FAILED = 1  # the run could not go on: an output could not be written, or a bug (the reason says which)
BAD_INPUT = 2  # refused before anything ran: the scene, an override, an option or the output folder
UNSTABLE = 3  # a guard stopped the run (density band, non-finite state, penetrations, no fluid left)
INTERRUPTED = 4  # SIGINT, SIGTERM or SIGHUP (the run closed its outputs and wrote its summary)

VERDICTS = {"stable": STABLE, "failed": FAILED, "unstable": UNSTABLE, "interrupted": INTERRUPTED}


def for_verdict(verdict):
    return VERDICTS.get(verdict, FAILED)
