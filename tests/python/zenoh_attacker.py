"""A foreign zenoh peer against a linked lashsim run, rebuilt from the security campaign's
reproducer (`zenoh_attack.py`, findings N1 and N2 of issue 31). It tries every attack at once,
for as long as it is told, and prints one JSON line of what it did and saw: the most peers it was connected to at once, what it
sent, and the genuine samples it saw.

Usage: zenoh_attacker.py RUN SECONDS ENDPOINT... [--zenoh-password-of SECRET_FILE]

With --zenoh-password-of it answers zenoh's user/password challenge with the password lashsim
derives from the secret (docs/cluster.md, "The secret"): it plays a peer that has learnt the
zenoh password but not the key of the link's message tags, so that only the tags stand
between it and the run. Attacks, all at once:
- flood: ship motion with sequence numbers 0, 1, 2, ... from the start (roll 0.7 rad), with a
  random tag;
- inject: for every genuine ship-motion sample it sees, the same sample with roll 0.7 rad under
  the genuine tag and attachment, and under the next sequence number;
- credit and done: 2^63 credit and `done` on every channel, with random and with copied tags;
- ready and export: fake announcements (old-style keys, and keys with a random nonce and tag);
- latched: answers to the run's description and scenario with foreign ones;
- live: the trailer's live lashings with L1's tension 9 990 kN, under a random tag and under
  the genuine tag of a sample it saw.
The payloads follow the schemas' .msg files (CDR, little-endian, 4-byte header): ShipMotion is
step (u64), t and 19 more float64s; in Lashings, L1's tension is the float64 at byte 28."""

import hashlib
import hmac
import json
import os
import struct
import sys
import threading
import time

import zenoh

TOPICS = ["ship/motion", "trailer/state", "trailer/lashings", "trailer/supports", "trailer/events"]
FORGED_TENSION = 9.99e6
FORGED_ROLL = 0.7


def ship_motion(step, roll):
    disp = [0.0, 0.0, 0.0, roll, 0.0, 0.0]
    return struct.pack("<4sQd18dd", b"\x00\x01\x00\x00", step, step * 0.01, *disp, *([0.0] * 12), 0.0)


def framed_hmac(key, *parts):
    """HMAC-SHA256 of the parts, each preceded by its length (u64, little-endian)."""
    m = hmac.new(key, digestmod=hashlib.sha256)
    for p in parts:
        m.update(len(p).to_bytes(8, "little"))
        m.update(p)
    return m.digest()


def zenoh_password(secret):
    key = framed_hmac(secret, b"lashsim link v1: message key")
    return framed_hmac(key, b"zenoh usrpwd password").hex()


def main(argv):
    run, secs = argv[0], float(argv[1])
    rest = argv[2:]
    user = password = None
    if "--zenoh-password-of" in rest:
        i = rest.index("--zenoh-password-of")
        with open(rest[i + 1], "rb") as f:
            user, password = "lashsim", zenoh_password(f.read().strip())
        del rest[i : i + 2]
    endpoints = rest
    conf = zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("connect/endpoints", json.dumps(endpoints))
    conf.insert_json5("listen/endpoints", "[]")
    # A peer refused by authentication goes on without it: open does not wait for ever.
    conf.insert_json5("connect/timeout_ms", "2000")
    conf.insert_json5("connect/exit_on_failure", "false")
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("scouting/gossip/enabled", "false")
    conf.insert_json5("transport/unicast/lowlatency", "true")
    conf.insert_json5("transport/unicast/qos/enabled", "false")
    if user is not None:
        conf.insert_json5("transport/auth/usrpwd/user", json.dumps(user))
        conf.insert_json5("transport/auth/usrpwd/password", json.dumps(password))
    s = zenoh.open(conf)
    sent = {k: 0 for k in ["flood", "inject", "credit", "done", "announce", "latched", "live"]}
    seen = {"ship/motion": 0, "live/trailer/lashings": 0}
    lock = threading.Lock()
    enc = zenoh.Encoding.APPLICATION_CDR.with_schema("lashsim/msg/ShipMotion")
    ship = s.declare_publisher(f"lashsim/{run}/ship/motion", encoding=enc, express=True)
    live = s.declare_publisher(f"lashsim/{run}/live/trailer/lashings")
    rand = lambda n: os.urandom(n)  # noqa: E731

    def on_ship(sample):
        a = bytes(sample.attachment.to_bytes()) if sample.attachment is not None else b""
        if len(a) < 8:
            return
        seq = int.from_bytes(a[:8], "little")
        d = bytearray(bytes(sample.payload.to_bytes()))
        # zenoh hands a session its own puts too: not those.
        if len(d) < 52 or struct.unpack_from("<d", d, 20 + 3 * 8)[0] == FORGED_ROLL:
            return
        with lock:
            seen["ship/motion"] += 1
        struct.pack_into("<d", d, 20 + 3 * 8, FORGED_ROLL)
        ship.put(bytes(d), attachment=a)
        ship.put(bytes(d), attachment=(seq + 1).to_bytes(8, "little") + a[8:])
        with lock:
            sent["inject"] += 2

    def on_live(sample):
        a = bytes(sample.attachment.to_bytes()) if sample.attachment is not None else b""
        d = bytearray(bytes(sample.payload.to_bytes()))
        if len(d) < 36 or struct.unpack_from("<d", d, 28)[0] == FORGED_TENSION:
            return
        with lock:
            seen["live/trailer/lashings"] += 1
        if len(d) >= 36:
            struct.pack_into("<d", d, 28, FORGED_TENSION)
            live.put(bytes(d), attachment=a)
            live.put(bytes(d), attachment=rand(32))
            with lock:
                sent["live"] += 2

    subs = [
        s.declare_subscriber(f"lashsim/{run}/ship/motion", on_ship),
        s.declare_subscriber(f"lashsim/{run}/live/trailer/lashings", on_live),
    ]
    tokens = []
    for t in TOPICS:
        for what in ["ready", "export"]:
            tokens.append(s.liveliness().declare_token(f"lashsim/{run}/link/{what}/{t}"))
            tokens.append(s.liveliness().declare_token(f"lashsim/{run}/link/{what}/{t}/{rand(16).hex()}/{rand(32).hex()}"))
            sent["announce"] += 2

    def answer(q):
        k = str(q.key_expr)
        if k.endswith("scenario"):
            body = json.dumps({"run": run, "label": "evil", "file": None, "text": 'name = "evil"', "overrides": [],
                               "base_dir": None}).encode()
        else:
            body = b"\x00\x01\x00\x00" + b"\xff" * 64
        q.reply(q.key_expr, body, attachment=rand(32))
        with lock:
            sent["latched"] += 1

    queryables = [s.declare_queryable(f"lashsim/{run}/run/{w}", answer) for w in ["description", "scenario"]]

    end = time.monotonic() + secs
    n = 0
    peers = 0
    while time.monotonic() < end:
        ship.put(ship_motion(n, FORGED_ROLL), attachment=n.to_bytes(8, "little") + rand(32))
        sent["flood"] += 1
        n += 1
        if n % 50 == 0:
            peers = max(peers, len(list(s.info.peers_zid())))
            for t in TOPICS:
                s.put(f"lashsim/{run}/link/credit/{t}", (2**63).to_bytes(8, "little") + rand(32))
                s.put(f"lashsim/{run}/link/done/{t}", rand(32))
                s.put(f"lashsim/{run}/link/done/{t}", b"")
                sent["credit"] += 1
                sent["done"] += 2
        time.sleep(0.001)
    with lock:
        print(json.dumps({"peers": peers, "sent": sent, "seen": seen}), flush=True)
    for x in subs + queryables:
        x.undeclare()
    for t in tokens:
        t.undeclare()
    s.close()


if __name__ == "__main__":
    main(sys.argv[1:])
