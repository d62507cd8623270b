// An independent Foxglove WebSocket client, written against the published protocol packages
// only (@foxglove/ws-protocol, ws), for tests/e2e/foxglove.rs. It connects to a lashsim live server,
// subscribes to a run's lashings and scene channels, and decodes each message with the schema
// the server advertised: ros2msg with @foxglove/rosmsg and @foxglove/rosmsg2-serialization,
// protobuf with protobufjs from the advertised FileDescriptorSet.
//
//   node client.mjs URL RUN COUNT [all]
//
// Prints one JSON object when COUNT lashings messages and at least one scene have arrived:
// {"lashings": [[step, t, [tension of each lashing, N]], ...], "scenes": n, "scene_ids": [...], "schemas": {...}}.
// With `all` it subscribes to every channel of the run, decodes every message, and runs until
// it is killed: the load of one real client, for benches/foxglove.rs.
import wsProtocol from "@foxglove/ws-protocol";
import rosmsg from "@foxglove/rosmsg";
import rosmsg2 from "@foxglove/rosmsg2-serialization";
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const { parse } = rosmsg;
const { MessageReader } = rosmsg2;

const [url, run, countArg, mode] = process.argv.slice(2);
const all = mode === "all";
const count = Number(countArg ?? 100);
const lashingsTopic = `lashsim/${run}/trailer/lashings`;
const sceneTopic = `lashsim/${run}/scene/entities`;

// The Foxglove SDK's server names the protocol `foxglove.sdk.v1` (inline schemas, the same
// messages as `foxglove.websocket.v1`, which this client package names); the client takes any
// subprotocol compatible with the spec.
const ws = new WebSocket(url, ["foxglove.sdk.v1", FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const decoders = new Map();
const out = { lashings: [], scenes: 0, scene_ids: [], schemas: {} };
let done = false;
let receiving = false;
let subscribed = false;

const timer = all ? null : setTimeout(() => {
  console.error(`timed out: ${out.lashings.length} lashings messages, ${out.scenes} scenes`);
  process.exit(3);
}, 60_000);

client.on("error", (e) => {
  console.error(`error: ${e}`);
  process.exit(2);
});

client.on("advertise", (channels) => {
  for (const c of channels) {
    if (c.topic !== lashingsTopic && c.topic !== sceneTopic && !(all && c.topic.startsWith(`lashsim/${run}/`))) continue;
    out.schemas[c.topic] = [c.schemaName, c.schemaEncoding ?? "", c.encoding];
    let decode;
    if (c.encoding === "cdr" && c.schemaEncoding === "ros2msg") {
      const reader = new MessageReader(parse(c.schema, { ros2: true }));
      decode = (data) => reader.readMessage(data);
    } else if (c.encoding === "protobuf") {
      const set = descriptor.FileDescriptorSet.decode(Buffer.from(c.schema, "base64"));
      const type = protobuf.Root.fromDescriptor(set).lookupType(c.schemaName);
      decode = (data) => type.toObject(type.decode(data), { defaults: true });
    } else {
      console.error(`unexpected encoding ${c.encoding} / ${c.schemaEncoding} on ${c.topic}`);
      process.exit(2);
    }
    const id = client.subscribe(c.id);
    decoders.set(id, { topic: c.topic, decode });
  }
  if (!subscribed && [...decoders.values()].some((d) => d.topic === lashingsTopic)) {
    // For a test that holds the run until the client has subscribed.
    subscribed = true;
    process.stderr.write("subscribed\n");
  }
});

client.on("message", ({ subscriptionId, data }) => {
  const d = decoders.get(subscriptionId);
  if (!d || done) return;
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  const m = d.decode(bytes);
  if (!receiving) {
    // For a test that waits until the client is in the stream (to stall or kill it there).
    receiving = true;
    process.stderr.write("receiving\n");
  }
  if (all) return;
  if (d.topic === lashingsTopic) {
    if (out.lashings.length < count) out.lashings.push([Number(m.step), m.t, m.lashings.map((l) => l.tension)]);
  } else {
    out.scenes += 1;
    if (out.scene_ids.length === 0) out.scene_ids = m.entities.map((e) => e.id);
  }
  if (out.lashings.length >= count && out.scenes > 0) {
    done = true;
    clearTimeout(timer);
    client.close();
    // Exit once the line is out: a pipe takes it asynchronously.
    process.stdout.write(JSON.stringify(out) + "\n", () => process.exit(0));
  }
});
