// Reads an MCAP file with the MCAP project's own TypeScript reader (@mcap/core) and decodes
// every message with Foxglove's OMG IDL decoder (@foxglove/omgidl-parser and
// -serialization) from the schema text the file carries, as Foxglove does; prints JSON.
//
//   node read_mcap.mjs FILE
//
// {"indexed": true|false, "indexed_error": "...", "statistics": {...},
//  "messages": [{"topic", "schema", "sequence", "log_time", "publish_time", "value"}]}
// The messages are the stream reader's (every whole record, also of a file cut short); a
// cleanly closed file is also read through its index (McapIndexedReader), and the two
// readings must hold the same messages (log time, topic, sequence). 64-bit integers are printed as strings. Exit 1 on any error.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { readFile } from "node:fs/promises";

const path = process.argv[2];
if (!path || process.argv.length !== 3) {
  console.error("usage: node read_mcap.mjs FILE");
  process.exit(2);
}
const bytes = new Uint8Array(await readFile(path));

const decoders = new Map(); // schema id -> MessageReader
function decoder(schema) {
  if (!decoders.has(schema.id)) {
    if (schema.encoding !== "omgidl") throw new Error(`schema ${schema.name}: encoding ${schema.encoding}`);
    const text = new TextDecoder().decode(schema.data);
    decoders.set(schema.id, new MessageReader(schema.name, parseIDL(text)));
  }
  return decoders.get(schema.id);
}

// The stream: every whole record in file order.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const schemas = new Map();
const channels = new Map();
const messages = [];
let footer = false;
for (let record; (record = stream.nextRecord()); ) {
  if (record.type === "Schema") schemas.set(record.id, record);
  else if (record.type === "Channel") channels.set(record.id, record);
  else if (record.type === "Footer") footer = true;
  else if (record.type === "Message") {
    const channel = channels.get(record.channelId);
    const schema = schemas.get(channel.schemaId);
    if (channel.messageEncoding !== "cdr") throw new Error(`${channel.topic}: encoding ${channel.messageEncoding}`);
    messages.push({
      topic: channel.topic,
      schema: schema.name,
      sequence: record.sequence,
      log_time: record.logTime,
      publish_time: record.publishTime,
      value: decoder(schema).readMessage(record.data),
    });
  }
}

// The index, when the file has one.
let indexed = false;
let indexed_error = "";
let statistics = null;
try {
  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  // The index gives the messages in log_time order, the stream in file order: samples of two
  // topics, received on two threads, may reach the file in the other order. Compared as sets.
  const key = (topic, m) => `${m.logTime ?? m.log_time} ${topic} ${m.sequence}`;
  const indexedKeys = [];
  for await (const m of reader.readMessages()) {
    indexedKeys.push(key(channels.get(m.channelId).topic, m));
  }
  const streamKeys = messages.map((m) => key(m.topic, m));
  indexedKeys.sort();
  streamKeys.sort();
  if (indexedKeys.length !== streamKeys.length) {
    throw new Error(`indexed ${indexedKeys.length} messages, the stream ${streamKeys.length}`);
  }
  indexedKeys.forEach((k, i) => {
    if (k !== streamKeys[i]) throw new Error(`indexed message ${k} is not the stream's ${streamKeys[i]}`);
  });
  indexed = true;
  const st = reader.statistics;
  statistics = st && { message_count: st.messageCount, chunk_count: st.chunkCount };
} catch (e) {
  indexed_error = String(e.message ?? e);
}

const json = JSON.stringify(
  { indexed, indexed_error, footer, statistics, messages },
  (key, v) => (typeof v === "bigint" ? v.toString() : ArrayBuffer.isView(v) ? Array.from(v) : v),
);
process.stdout.write(json + "\n");
