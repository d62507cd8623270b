"""A Python monitor of a live lashsim run: prints lashing tensions, named as the run names them.

    python examples/python/monitor.py --run RUN [--lashing L1] [--count N]

It reads the run's description (`lashsim/<run>/run/description`, latched: the run publishes
it once and every subscriber that joins later gets it) for the lashing ids, then the lossy
live copy `lashsim/<run>/live/trailer/lashings`, with the `iceoryx2` package (0.10) and the
ctypes mirrors generated in schemas/python, so it can neither slow the run nor take samples
from the recorder. First a header `# step t_s <id>_tension_N ...`, then one line per message.
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "schemas", "python"))

import iceoryx2 as iox2  # noqa: E402
from lashsim_messages import Lashings, RunDescription  # noqa: E402


def open_service(node, payload, name, deadline, **settings):
    """Open an existing service of the run, retrying until it exists or `deadline` passes."""
    while True:
        try:
            b = node.service_builder(iox2.ServiceName.new(name)).publish_subscribe(payload)
            for key, value in settings.items():
                b = getattr(b, key)(value)
            return b.open()
        except Exception:  # the service does not exist yet
            if time.monotonic() > deadline:
                raise SystemExit(f"no service {name}: is run `{name.split('/')[1]}` live?")
            time.sleep(0.05)


def receive(subscriber, deadline):
    """The next sample, or None once `deadline` passes."""
    while time.monotonic() < deadline:
        sample = subscriber.receive()
        if sample is not None:
            return sample.payload().contents
        time.sleep(0.001)
    return None


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", required=True, help="run id")
    p.add_argument("--lashing", action="append", default=[], help="lashing id to print (default: every one)")
    p.add_argument("--count", type=int, default=0, help="stop after this many messages (0: run on)")
    p.add_argument("--timeout", type=float, default=30.0, help="give up after this many seconds")
    a = p.parse_args()

    iox2.set_log_level_from_env_or(iox2.LogLevel.Error)
    node = iox2.NodeBuilder.new().create(iox2.ServiceType.Ipc)
    deadline = time.monotonic() + a.timeout
    # The run's own settings for its description and its live copies.
    described = open_service(
        node, RunDescription, RunDescription.service_name(a.run, live=False), deadline,
        enable_safe_overflow=True, subscriber_max_buffer_size=1, history_size=1, max_publishers=1,
    )
    d = receive(described.subscriber_builder().create(), deadline)
    if d is None:
        print(f"# run {a.run} published no description", file=sys.stderr)
        return 1
    ids = [d.lashings[i].id.decode() for i in range(d.n_lashings)]
    chosen = a.lashing or ids
    missing = [x for x in chosen if x not in ids]
    if missing:
        print(f"# no lashing {', '.join(missing)} in run {a.run}: it has {', '.join(ids)}", file=sys.stderr)
        return 2
    index = [ids.index(x) for x in chosen]

    service = open_service(
        node, Lashings, Lashings.service_name(a.run), deadline,
        enable_safe_overflow=True, subscriber_max_buffer_size=16, history_size=1, max_publishers=1,
    )
    subscriber = service.subscriber_builder().create()
    print(f"# scenario {d.scenario_name.decode()}, run {d.run_id.decode()}: {Lashings.service_name(a.run)}")
    print("# step t_s " + " ".join(f"{x}_tension_N" for x in chosen), flush=True)
    got = 0
    while True:
        m = receive(subscriber, deadline)
        if m is None:
            break
        print(f"{m.step} {m.t!r} " + " ".join(repr(m.lashings[i].tension) for i in index), flush=True)
        got += 1
        if a.count and got >= a.count:
            return 0
    print(f"# timed out after {got} messages", file=sys.stderr)
    return 0 if got else 1


if __name__ == "__main__":
    raise SystemExit(main())
