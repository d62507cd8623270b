"""Decode every message of a lashsim MCAP recording with the third-party `mcap`,
`mcap-ros2-support` (the `ros2msg` channels) and `mcap-protobuf-support` (the 3D scene's
Foxglove channels) readers, and print them as JSON: {topic: [message fields, ...]}, plus the
file's metadata and attachments. Used by tests/e2e to compare with the Rust side.

    decode_recording.py FILE [--first=N] [TOPIC_SUFFIX ...]

With topic suffixes (`trailer/events`, `scene/entities`, ...) only the channels whose topic
ends with one of them are decoded: the readers take about a millisecond a message, and a test
that checks one channel need not wait for the others. With `--first=N`, only the first N
messages of each channel are decoded (the others are read, not decoded)."""

import json
import sys

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory
from google.protobuf.json_format import MessageToDict


def fields(msg):
    if hasattr(msg, "DESCRIPTOR"):
        return MessageToDict(msg, preserving_proto_field_name=True, always_print_fields_with_no_presence=True)
    if isinstance(msg, (bool, int, float, str)):
        return msg
    if isinstance(msg, (list, tuple)):
        return [fields(x) for x in msg]
    if hasattr(msg, "__slots__"):
        return {k: fields(getattr(msg, k)) for k in msg.__slots__}
    return {k: fields(v) for k, v in vars(msg).items() if not k.startswith("_")}


def main(path, args):
    first = None
    suffixes = []
    for a in args:
        if a.startswith("--first="):
            first = int(a[len("--first="):])
        else:
            suffixes.append(a)
    out = {"messages": {}, "metadata": {}, "attachments": {}, "schemas": {}, "headers": {}}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory(), ProtobufDecoderFactory()])
        topics = None
        if suffixes:
            channels = reader.get_summary().channels.values()
            topics = [c.topic for c in channels if any(c.topic.endswith("/" + s) for s in suffixes)]
        factories = [DecoderFactory(), ProtobufDecoderFactory()]
        decoders, counts = {}, {}
        for schema, channel, message in reader.iter_messages(topics=topics):
            n = counts.get(channel.topic, 0)
            if first is not None and n >= first:
                continue
            counts[channel.topic] = n + 1
            if channel.id not in decoders:
                found = [f.decoder_for(channel.message_encoding, schema) for f in factories]
                decoders[channel.id] = next(d for d in found if d is not None)
            decoded = decoders[channel.id](message.data)
            out["messages"].setdefault(channel.topic, []).append(fields(decoded))
            out["headers"].setdefault(channel.topic, []).append([message.sequence, message.log_time, message.publish_time])
            # A protobuf schema is a binary FileDescriptorSet: its size stands for it.
            data = schema.data.decode() if schema.encoding != "protobuf" else f"{len(schema.data)} bytes"
            out["schemas"][channel.topic] = [schema.name, schema.encoding, data, channel.message_encoding]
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
    main(sys.argv[1], sys.argv[2:])
