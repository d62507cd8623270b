"""Check a lashsim recording's 3D scene against a hand calculation, with third-party readers only.

The scene (`foxglove.SceneUpdate`, `foxglove.FrameTransforms`, protobuf) is decoded with
`mcap-protobuf-support`; the trailer's state (`lashsim/msg/TrailerState`, CDR) with
`mcap-ros2-support`. The scenario comes from the recording's own metadata (its text and the
`--set` overrides it was run with), read with `tomllib`.

For the rigid chassis (`trailer.chassis = "rigid"`) the coordinates are, as docs/model.md
defines them, q = [x, y, z, pitch, yaw, roll_1 .. roll_n]. Section j's centre of mass is at

    c_j = (s_j, 0, Z_T + Z_G) + (x + Z_G*pitch, y + yaw*a_j - Z_G*roll_j, z - pitch*a_j)

with a_j = s_j - (the trailer's centre-of-mass station), and it is rotated by
R_j = Rz(yaw) Ry(pitch) Rx(roll_j). A lashing on section j, side sign sigma (+1 port), has its
spar end at c_j + R_j (0, sigma*B, -(Z_G + Z_spar)) and its deck point at `deck_point_m`, all in
the trailer (deck) frame. Every lashing line of every scene must run between those two points
within 1 mm; the ship's frame must carry the recorded ship motion.

Prints JSON: {"scenes": n, "lines": n, "worst_mm": x, "ship_worst": x, "labels": [...]}.
"""

import json
import math
import sys
import tomllib

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory
from mcap_ros2.decoder import DecoderFactory as Ros2DecoderFactory


def apply_override(doc, line):
    path, value = line.split("=", 1)
    try:
        value = tomllib.loads(f"v = {value}")["v"]
    except tomllib.TOMLDecodeError:
        value = value
    keys = path.strip().split(".")
    node = doc
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
    last = keys[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


def rot_x(a, v):
    c, s = math.cos(a), math.sin(a)
    return [v[0], c * v[1] - s * v[2], s * v[1] + c * v[2]]


def rot_y(a, v):
    c, s = math.cos(a), math.sin(a)
    return [c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2]]


def rot_z(a, v):
    c, s = math.cos(a), math.sin(a)
    return [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]


def quat_zyx(roll, pitch, yaw):
    """The quaternion (x, y, z, w) of Rz(yaw) Ry(pitch) Rx(roll), written out."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]


def main(path):
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[Ros2DecoderFactory(), ProtobufDecoderFactory()])
        meta = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        states, ships, scenes, frames = {}, {}, [], []
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            if channel.topic.endswith("/trailer/state"):
                states[message.sequence] = list(decoded.q)
            elif channel.topic.endswith("/ship/motion"):
                ships[message.sequence] = list(decoded.disp)
            elif channel.topic.endswith("/scene/entities"):
                assert schema.name == "foxglove.SceneUpdate" and schema.encoding == "protobuf", schema
                scenes.append((message.sequence, decoded))
            elif channel.topic.endswith("/scene/transforms"):
                assert schema.name == "foxglove.FrameTransforms", schema
                frames.append((message.sequence, decoded))

    doc = tomllib.loads(meta["lashsim"]["scenario"])
    for line in filter(None, meta["lashsim"]["overrides"].split("\n")):
        apply_override(doc, line)
    trailer = doc["trailer"]
    if trailer.get("chassis") != "rigid":
        sys.exit(f"the hand calculation is for trailer.chassis = rigid, not {trailer.get('chassis')}")
    zt, zg = trailer["spine_height_m"], trailer["cg_above_spine_m"]
    sections = trailer["sections"]
    index = {s["name"]: j for j, s in enumerate(sections)}
    mass = sum(s["mass_t"] for s in sections)
    x_ref = sum(s["mass_t"] * s["station_m"] for s in sections) / mass

    def spar_end(q, lashing):
        j = index[lashing["section"]]
        x, y, z, pitch, yaw = q[:5]
        roll = q[5 + j]
        s = sections[j]["station_m"]
        a = s - x_ref
        c = [s + x + zg * pitch, y + yaw * a - zg * roll, zt + zg + z - pitch * a]
        sigma = 1.0 if lashing["side"] == "port" else -1.0
        body = [0.0, sigma * lashing["spar_half_width_m"], -(zg + lashing["spar_below_spine_m"])]
        r = rot_z(yaw, rot_y(pitch, rot_x(roll, body)))
        return [c[k] + r[k] for k in range(3)]

    worst, lines, labels = 0.0, 0, set()
    for step, update in scenes:
        q = states[step]
        drawn = {e.id: e for e in update.entities}
        for lashing in doc["lashings"]:
            e = drawn[f"lashing/{lashing['id']}"]
            assert e.frame_id == "deck", e.frame_id
            points = [[p.x, p.y, p.z] for p in e.lines[0].points]
            want = [lashing["deck_point_m"], spar_end(q, lashing)]
            for got, expected in zip(points, want):
                worst = max(worst, max(abs(g - w) for g, w in zip(got, expected)))
            lines += 1
            labels.add(e.texts[0].text.split(" ")[0])
    ship_worst = 0.0
    for step, tfs in frames:
        ship = next(t for t in tfs.transforms if t.child_frame_id == "ship")
        assert ship.parent_frame_id == "world"
        d = ships[step]
        got = [ship.translation.x, ship.translation.y, ship.translation.z]
        ship_worst = max(ship_worst, max(abs(g - w) for g, w in zip(got, d[:3])))
        qw = quat_zyx(d[3], d[4], d[5])
        qg = [ship.rotation.x, ship.rotation.y, ship.rotation.z, ship.rotation.w]
        sign = 1.0 if sum(a * b for a, b in zip(qw, qg)) >= 0 else -1.0
        ship_worst = max(ship_worst, max(abs(sign * g - w) for g, w in zip(qg, qw)))
    json.dump(
        {"scenes": len(scenes), "frames": len(frames), "lines": lines, "worst_mm": worst * 1e3,
         "ship_worst": ship_worst, "labels": sorted(labels)},
        sys.stdout,
    )


if __name__ == "__main__":
    main(sys.argv[1])
