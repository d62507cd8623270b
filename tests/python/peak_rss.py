"""Run a command and write its peak resident memory, in bytes, to a file.

    python peak_rss.py OUT COMMAND [ARG ...]

The peak is the kernel's ru_maxrss of the command as wait4 returns it: the largest of the
command's own and of every descendant it waited for (what GNU time prints as "Maximum resident
set size"). It is measured from this small process, not from the test that runs it, because a
process started straight from a large one (a test harness) inherits that one's high-water mark
when it executes its program (Linux records the old address space's peak at exec). Standard
input, output and error are the command's; the exit status is the command's (128 + N for a
signal N).
"""

import os
import sys

out, argv = sys.argv[1], sys.argv[2:]
pid = os.fork()
if pid == 0:
    try:
        os.execvp(argv[0], argv)
    finally:
        os._exit(127)
_, status, usage = os.wait4(pid, 0)
with open(out, "w") as f:
    f.write(f"{usage.ru_maxrss * 1024}\n")  # Linux gives KiB
sys.exit(os.waitstatus_to_exitcode(status) if os.WIFEXITED(status) else 128 + os.WTERMSIG(status))
