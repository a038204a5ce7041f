// What Lichtblick and Foxglove see (issue 21): a Foxglove WebSocket client from npm (@foxglove/ws-protocol, the
// one those apps are built on) subscribes to a topic of the bridge and decodes its ros1 bytes against the
// definition the bridge advertised (@foxglove/rosmsg parses it, @foxglove/rosmsg-serialization reads the bytes).
// Writes --out JSON: {channel, fields, messages: [{receipt_ns, bytes, roundtrip, message}]}; console_browser.py
// compares the messages with the same cycles received over ROS.
//   node protocol_hw_state.mjs --url ws://127.0.0.1:PORT/ --topic /pilot/hw/state --count 30 --out out.json
import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";

const require = createRequire(new URL("../../web/package.json", import.meta.url));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg-serialization");
const WebSocket = require("ws");

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
const count = Number(args.count ?? 30);
const timeout = setTimeout(() => fail(`fewer than ${count} messages of ${args.topic} within 60 s`), 60000);

function fail(why) {
  console.error(`protocol_hw_state: ${why}`);
  process.exit(1);
}

const client = new FoxgloveClient({ ws: new WebSocket(args.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const out = { channel: null, fields: [], messages: [] };
let reader, writer;
client.on("error", (e) => fail(`WebSocket error: ${e?.message ?? e}`));
client.on("advertise", (channels) => {
  const c = channels.find((ch) => ch.topic === args.topic);
  if (!c || reader) return;
  if (c.encoding !== "ros1") fail(`${args.topic}: encoding ${c.encoding}, not ros1`);
  const definitions = parse(c.schema, { ros2: false });
  reader = new MessageReader(definitions);
  writer = new MessageWriter(definitions);
  out.channel = { id: c.id, topic: c.topic, encoding: c.encoding, schemaName: c.schemaName };
  out.fields = definitions[0].definitions.filter((f) => !f.isConstant).map((f) => `${f.type} ${f.name}`);
  client.subscribe(c.id);
});
client.on("message", ({ timestamp, data }) => {
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  const message = reader.readMessage(bytes);
  // The decoded message written back gives the same bytes: every byte was read, none was left over.
  const again = writer.writeMessage(message);
  const roundtrip = again.length === bytes.length && again.every((b, i) => b === bytes[i]);
  out.messages.push({ receipt_ns: String(timestamp), bytes: bytes.length, roundtrip, message });
  if (out.messages.length >= count) {
    clearTimeout(timeout);
    writeFileSync(args.out, JSON.stringify(out, (k, v) => (typeof v === "bigint" ? v.toString() : v), 1));
    client.close();
    process.exit(0);
  }
});
