"""Independent reader of a saltus MCAP file: decodes every channel with the PyPI packages
`mcap` and `mcap-protobuf-support`, using only the descriptors stored in the file, and prints a
JSON summary for the Rust test that ran the simulation to compare against.

Usage: python3 tests/read_mcap.py FILE.mcap [--stream | --messages]
--stream reads record by record without the summary section (as for a file cut short).
--messages prints every message as [topic, log_time, sequence, sha256 of its bytes], in file
order, for comparing two files message by message.
"""
import hashlib
import json
import struct
import sys

from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap.records import Message, Channel, Schema
from mcap_protobuf.decoder import DecoderFactory


def floats(data, offset, stride, count, fmt="<f"):
    return [struct.unpack_from(fmt, data, offset + i * stride)[0] for i in range(count)]


def summarise(messages):
    out = {"topics": {}}
    for topic, schema_name, log_time, msg in messages:
        t = out["topics"].setdefault(topic, {"schema": schema_name, "count": 0, "log_times": []})
        t["metadata"] = summarise.metadata.get(topic, {})
        t["count"] += 1
        t["log_times"].append(log_time)
        if topic == "/particles/state":
            t["last"] = {
                "time": msg.time,
                "particles": [
                    {
                        "id": p.id,
                        "position": list(p.position),
                        "velocity": list(p.velocity),
                        "spin": list(p.spin),
                        "diameter": p.diameter,
                        "fixed": p.fixed,
                    }
                    for p in msg.particles
                ],
            }
        elif topic == "/particles/cloud":
            n = len(msg.data) // msg.point_stride
            offsets = {f.name: f.offset for f in msg.fields}
            pts = [list(struct.unpack_from("<3f", msg.data, i * msg.point_stride)) for i in range(n)]
            last = {"fields": [f.name for f in msg.fields], "points": pts, "frame_id": msg.frame_id}
            if "speed" in offsets:
                last["speed"] = floats(msg.data, offsets["speed"], msg.point_stride, n)
                last["rgb"] = [list(msg.data[i * msg.point_stride + offsets["red"]:][:3]) for i in range(n)]
            t["last"] = last
        elif schema_name == "foxglove.RawImage":
            t["last"] = {
                "width": msg.width,
                "height": msg.height,
                "encoding": msg.encoding,
                "step": msg.step,
                "rgb": [list(msg.data[i:i + 3]) for i in range(0, len(msg.data), 3)],
            }
        elif schema_name == "foxglove.Grid":
            n = len(msg.data) // msg.cell_stride
            t["last"] = {
                "columns": msg.column_count,
                "rows": n // msg.column_count,
                "cell_size": [msg.cell_size.x, msg.cell_size.y],
                "origin": [msg.pose.position.x, msg.pose.position.y, msg.pose.position.z],
                "orientation": [msg.pose.orientation.x, msg.pose.orientation.y, msg.pose.orientation.z, msg.pose.orientation.w],
                "fields": [f.name for f in msg.fields],
                "values": list(struct.unpack_from("<%df" % n, msg.data, 0)),
            }
        elif schema_name == "foxglove.VoxelGrid":
            n = len(msg.data) // msg.cell_stride
            offsets = {f.name: f.offset for f in msg.fields}
            t["last"] = {
                "columns": msg.column_count,
                "rows": msg.row_count,
                "slices": n // (msg.column_count * msg.row_count),
                "cell_size": [msg.cell_size.x, msg.cell_size.y, msg.cell_size.z],
                "fields": [f.name for f in msg.fields],
                "values": {k: floats(msg.data, o, msg.cell_stride, n) for k, o in offsets.items()},
            }
        elif topic == "/fluid/field":
            t["last"] = {k: list(getattr(msg, k)) for k in ["x", "y", "z", "u", "v", "w", "p"]}
            t["last"]["time"] = msg.time
        elif topic.startswith("/diagnostics"):
            row = {f.name: getattr(msg, f.name) for f in msg.DESCRIPTOR.fields}
            t.setdefault("series", []).append(row)
        elif topic == "/particles":
            ent = msg.entities[0]
            t["last"] = {
                "entity": ent.id,
                "frame_id": ent.frame_id,
                "centres": [[s.pose.position.x, s.pose.position.y, s.pose.position.z] for s in ent.spheres],
                "diameters": [[s.size.x, s.size.y, s.size.z] for s in ent.spheres],
            }
    return out


def indexed(path):
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summarise.metadata = {c.topic: dict(c.metadata) for c in reader.get_summary().channels.values()}
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=True):
            yield channel.topic, schema.name, message.log_time, decoded
        attachments = list(reader.iter_attachments())
    summarise.attachments = [a.name for a in attachments]


def streamed(path):
    """Reads without the summary or index, as a reader of a truncated file must."""
    factory = DecoderFactory()
    schemas, channels, decoders = {}, {}, {}
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, skip_magic=False).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                    summarise.metadata[record.topic] = dict(record.metadata)
                elif isinstance(record, Message):
                    ch = channels[record.channel_id]
                    sc = schemas[ch.schema_id]
                    if ch.id not in decoders:
                        decoders[ch.id] = factory.decoder_for(ch.message_encoding, sc)
                    yield ch.topic, sc.name, record.log_time, decoders[ch.id](record.data)
        except Exception as e:  # a truncated file ends in a partial record
            summarise.stream_error = str(e)


def messages(path):
    with open(path, "rb") as f:
        reader = make_reader(f)
        return [
            [channel.topic, message.log_time, message.sequence, hashlib.sha256(message.data).hexdigest()]
            for _, channel, message in reader.iter_messages(log_time_order=False)
        ]


def finite_or_none(x):
    """JSON has no NaN: a quantity the scene does not have (NaN) is written as null."""
    if isinstance(x, float) and (x != x or x in (float("inf"), float("-inf"))):
        return None
    if isinstance(x, dict):
        return {k: finite_or_none(v) for k, v in x.items()}
    if isinstance(x, list):
        return [finite_or_none(v) for v in x]
    return x


def main():
    path = sys.argv[1]
    if "--messages" in sys.argv[2:]:
        json.dump(messages(path), sys.stdout)
        return
    stream = "--stream" in sys.argv[2:]
    summarise.attachments = []
    summarise.stream_error = None
    summarise.metadata = {}
    out = summarise(streamed(path) if stream else indexed(path))
    out["attachments"] = summarise.attachments
    out["stream_error"] = summarise.stream_error
    json.dump(finite_or_none(out), sys.stdout, allow_nan=False)


if __name__ == "__main__":
    main()
