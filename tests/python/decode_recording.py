"""Decode every message of a lashsim MCAP recording with the third-party `mcap`,
`mcap-ros2-support` (the `ros2msg` channels) and `mcap-protobuf-support` (the 3D scene's
Foxglove channels) readers, and print them as JSON: {topic: [message fields, ...]}, plus the
file's metadata and attachments. Used by tests/recording.rs to compare with the Rust side."""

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


def main(path):
    out = {"messages": {}, "metadata": {}, "attachments": {}, "schemas": {}, "headers": {}}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory(), ProtobufDecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages():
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
    main(sys.argv[1])
