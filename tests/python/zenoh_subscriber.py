"""A plain zenoh subscriber on a linked run's key, decoding what it gets with a CDR reader
nobody here wrote: the Python `eclipse-zenoh` package and `mcap-ros2-support`'s dynamic
decoder, fed the `.msg` definition that the sample's encoding names
(`application/cdr;lashsim/msg/ShipMotion` -> schemas/ShipMotion.msg).

Usage: zenoh_subscriber.py ENDPOINT KEY COUNT. Connects to ENDPOINT only (no scouting, no
gossip), prints one JSON line per sample: its encoding and its decoded fields."""

import json
import os
import sys
import threading

import zenoh
from mcap_ros2._dynamic import generate_dynamic

sys.path.insert(0, os.path.dirname(__file__))
from decode_recording import fields  # noqa: E402  (the same decoded-message walk)

SCHEMAS = os.path.join(os.path.dirname(__file__), "..", "..", "schemas")


def main(endpoint, key, count):
    conf = zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
    conf.insert_json5("listen/endpoints", "[]")
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("scouting/gossip/enabled", "false")
    # As lashsim's link: no batching, no priority queues (the two sides must agree).
    conf.insert_json5("transport/unicast/lowlatency", "true")
    conf.insert_json5("transport/unicast/qos/enabled", "false")
    decoders = {}
    lines = []
    done = threading.Event()

    def on_sample(sample):
        if done.is_set():
            return
        encoding = str(sample.encoding)
        base, _, schema = encoding.partition(";")
        if base != "application/cdr" or not schema:
            lines.append({"error": f"encoding {encoding!r} names no CDR schema"})
            done.set()
            return
        if schema not in decoders:
            name = schema.rsplit("/", 1)[-1]
            with open(os.path.join(SCHEMAS, f"{name}.msg")) as f:
                decoders[schema] = generate_dynamic(schema, f.read())[schema]
        lines.append({"encoding": encoding, "fields": fields(decoders[schema](bytes(sample.payload)))})
        if len(lines) >= count:
            done.set()

    with zenoh.open(conf) as session:
        sub = session.declare_subscriber(key, on_sample)
        print("subscribed", flush=True, file=sys.stderr)
        ok = done.wait(60)
        sub.undeclare()
    for l in lines[:count]:
        print(json.dumps(l))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], int(sys.argv[3])))
