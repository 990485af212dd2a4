// Reads an MCAP file with @mcap/core (an independent implementation of the format) and decodes
// the first message of every channel from the schema stored in the file alone: parsed by
// Foxglove's OMG IDL parser, decoded by xcdr_decoder.mjs ("first") and, where it can, by
// Foxglove's own decoder ("foxglove"; its error text where it cannot). Prints one JSON object;
// exits 1 on any error of the file (a bad CRC included).
//
//   node read_recording.mjs FILE.mcap
import fs from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { XcdrDecoder } from "./xcdr_decoder.mjs";

const file = process.argv[2];
const bytes = fs.readFileSync(file);
const decompressHandlers = await loadDecompressHandlers();

// 1. Record by record, front to back, checking every chunk's CRC and the data section's.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
const records = {};
for (let r; (r = stream.nextRecord()); ) records[r.type] = (records[r.type] ?? 0) + 1;
if (!stream.done()) throw new Error("the stream reader did not reach the end of the file");

// 2. Through the summary and the chunk and message indexes, as a seeking reader does.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const channels = {};
for (const [id, ch] of indexed.channelsById) {
  const schema = indexed.schemasById.get(ch.schemaId);
  channels[ch.topic] = {
    id,
    schema: schema?.name ?? "",
    schema_encoding: schema?.encoding ?? "",
    message_encoding: ch.messageEncoding,
    metadata: Object.fromEntries(ch.metadata),
    messages: 0,
  };
}
const first = {};
const foxglove = {};
let messages = 0;
let lastLogTime = -1n;
let ordered = true;
for await (const m of indexed.readMessages({ validateCrcs: true })) {
  ++messages;
  if (m.logTime < lastLogTime) ordered = false;
  lastLogTime = m.logTime;
  const ch = indexed.channelsById.get(m.channelId);
  channels[ch.topic].messages++;
  if (first[ch.topic] !== undefined) continue;
  const schema = indexed.schemasById.get(ch.schemaId);
  const definitions = parseIDL(new TextDecoder().decode(schema.data));
  first[ch.topic] = new XcdrDecoder(definitions).decode(schema.name, m.data);
  try {
    foxglove[ch.topic] = new MessageReader(schema.name, definitions).readMessage(m.data);
  } catch (e) {
    foxglove[ch.topic] = { error: String(e.message ?? e) };
  }
}

const json = (value) =>
  JSON.stringify(value, (_k, v) =>
    typeof v === "bigint" ? Number(v) : ArrayBuffer.isView(v) ? Array.from(v) : v,
  );
console.log(
  json({
    records,
    messages,
    ordered,
    chunks: indexed.chunkIndexes.length,
    statistics_messages: indexed.statistics?.messageCount,
    channels,
    first,
    foxglove,
  }),
);
