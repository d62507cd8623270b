"""A Python monitor of a live lashsim run: prints every lashing's tension as it arrives.

    python examples/python/monitor.py --run RUN [--count N]

It opens the lossy live copy `lashsim/<run>/live/trailer/lashings` with the `iceoryx2`
package (0.10) and the ctypes mirrors in schemas/python, so it can neither slow the run nor
take samples from the recorder. One line per message: `step t tension_1 ... tension_n` (N).
"""

import argparse
import ctypes
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "schemas", "python"))

import iceoryx2 as iox2  # noqa: E402
from lashsim_messages import Lashings  # noqa: E402


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", required=True, help="run id")
    p.add_argument("--count", type=int, default=0, help="stop after this many messages (0: run on)")
    p.add_argument("--timeout", type=float, default=30.0, help="give up after this many seconds")
    a = p.parse_args()

    iox2.set_log_level_from_env_or(iox2.LogLevel.Error)
    node = iox2.NodeBuilder.new().create(iox2.ServiceType.Ipc)
    name = iox2.ServiceName.new(f"lashsim/{a.run}/live/trailer/lashings")
    # The run's own settings for the live copy (lossy, a short buffer and one sample of history).
    service = (
        node.service_builder(name)
        .publish_subscribe(Lashings)
        .enable_safe_overflow(True)
        .subscriber_max_buffer_size(16)
        .history_size(1)
        .max_publishers(1)
        .max_subscribers(32)
        .open_or_create()
    )
    subscriber = service.subscriber_builder().create()
    print(f"# subscribed to {name.to_string()}", flush=True)
    got = 0
    deadline = time.monotonic() + a.timeout
    while time.monotonic() < deadline:
        sample = subscriber.receive()
        if sample is None:
            time.sleep(0.001)
            continue
        m = sample.payload().contents
        tensions = " ".join(f"{m.lashings[i].tension:.3f}" for i in range(m.count))
        print(f"{m.step} {m.t:.3f} {tensions}", flush=True)
        got += 1
        if a.count and got >= a.count:
            return 0
    print(f"# timed out after {got} messages", file=sys.stderr)
    return 0 if got else 1


if __name__ == "__main__":
    raise SystemExit(main())
