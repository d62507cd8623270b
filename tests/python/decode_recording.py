"""Decode every message of a lashsim MCAP recording with the third-party `mcap` and
`mcap-ros2-support` readers, and print them as JSON: {topic: [message fields, ...]}, plus the
file's metadata and attachments. Used by tests/recording.rs to compare with the Rust side."""

import json
import sys

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def fields(msg):
    if isinstance(msg, (bool, int, float, str)):
        return msg
    if isinstance(msg, (list, tuple)):
        return [fields(x) for x in msg]
    if hasattr(msg, "__slots__"):
        return {k: fields(getattr(msg, k)) for k in msg.__slots__}
    return {k: fields(v) for k, v in vars(msg).items() if not k.startswith("_")}


def main(path):
    out = {"messages": {}, "metadata": {}, "attachments": {}, "schemas": {}, "headers": {}}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            out["messages"].setdefault(channel.topic, []).append(fields(decoded))
            out["headers"].setdefault(channel.topic, []).append([message.sequence, message.log_time, message.publish_time])
            out["schemas"][channel.topic] = [schema.name, schema.encoding, schema.data.decode(), channel.message_encoding]
        for m in reader.iter_metadata():
            out["metadata"][m.name] = dict(m.metadata)
        for a in reader.iter_attachments():
            out["attachments"][a.name] = [a.media_type, a.data.decode()]
        summary = reader.get_summary()
        out["statistics"] = {
            "message_count": summary.statistics.message_count,
            "chunk_count": summary.statistics.chunk_count,
            "compression": sorted({c.compression for c in summary.chunk_indexes}),
        }
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
