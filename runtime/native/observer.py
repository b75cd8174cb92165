"""observer.c: De Luca's observer recursion (a static helper of the monitor's kernels, monitor.c) and
`armguard_momentum_rule`, the replay's kernel over N samples (typed where it is called,
runtime/logs/replay_kernel.py); it has no struct to mirror."""

C_FILE = "observer.c"
MIRRORS = ()
