"""What every benchmark prints beside its numbers: the machine's load (the shared machines run the
same build 2-5x slower from hour to hour, so absolute figures mean little without it)."""


def loadavg() -> str:
    """The 1-minute load average from /proc/loadavg ("n/a" where there is none)."""
    try:
        return open("/proc/loadavg").read().split(" ")[0]
    except OSError:
        return "n/a"
