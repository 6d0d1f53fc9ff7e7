#!/usr/bin/env node
// Independent reader check: reads an MCAP file with @mcap/core, once through the index
// (McapIndexedReader, CRCs validated) and once linearly (McapStreamReader), and prints per
// topic: message count, first/last log time, schema name, message encoding, channel metadata,
// payload bytes and an order-independent payload hash (sum of FNV-1a 32 of each payload, mod
// 2^32), as JSON. Times are decimal strings (nanoseconds).
//   node read_mcap.cjs FILE      (modules from NODE_PATH, see deploy/install-npm-deps.sh)
"use strict";

const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const zstd = require("@foxglove/wasm-zstd");
const lz4 = require("@foxglove/wasm-lz4");

function fnv1a(data) {
  let h = 0x811c9dc5;
  for (let i = 0; i < data.length; i++) {
    h ^= data[i];
    h = Math.imul(h, 0x01000193) >>> 0;
  }
  return h >>> 0;
}

function tally(topics, channel, schemaName, message) {
  let t = topics[channel.topic];
  if (!t) {
    t = topics[channel.topic] = {
      count: 0,
      first_log_time: null,
      last_log_time: null,
      schema: schemaName,
      message_encoding: channel.messageEncoding,
      metadata: Object.fromEntries(channel.metadata),
      bytes: 0,
      hash: 0,
    };
  }
  t.count++;
  const time = message.logTime;
  if (t.first_log_time === null || time < BigInt(t.first_log_time)) t.first_log_time = time.toString();
  if (t.last_log_time === null || time > BigInt(t.last_log_time)) t.last_log_time = time.toString();
  t.bytes += message.data.length;
  t.hash = (t.hash + fnv1a(message.data)) >>> 0;
}

async function main() {
  const file = process.argv[2];
  if (!file) throw new Error("usage: read_mcap.cjs FILE");
  await zstd.isLoaded;
  await lz4.isLoaded;
  const decompressHandlers = {
    zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
    lz4: (buffer, size) => lz4(buffer, Number(size)),
  };

  const fd = fs.openSync(file, "r");
  const size = fs.fstatSync(fd).size;
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const out = new Uint8Array(Number(length));
      fs.readSync(fd, out, 0, Number(length), Number(offset));
      return out;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const indexed = { topics: {}, message_count: 0, in_log_time_order: true };
  let last = -1n;
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(message.channelId);
    const schema = reader.schemasById.get(channel.schemaId);
    tally(indexed.topics, channel, schema ? schema.name : null, message);
    indexed.message_count++;
    if (message.logTime < last) indexed.in_log_time_order = false;
    last = message.logTime;
  }
  const st = reader.statistics;
  indexed.profile = reader.header.profile;
  indexed.library = reader.header.library;
  indexed.chunk_count = reader.chunkIndexes.length;
  indexed.statistics = st && {
    message_count: st.messageCount.toString(),
    channel_count: st.channelCount,
    schema_count: st.schemaCount,
    chunk_count: st.chunkCount,
    message_start_time: st.messageStartTime.toString(),
    message_end_time: st.messageEndTime.toString(),
  };
  fs.closeSync(fd);

  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(fs.readFileSync(file));
  const linear = { topics: {}, message_count: 0, records: {} };
  const channels = new Map();
  const schemas = new Map();
  for (let record; (record = stream.nextRecord()); ) {
    linear.records[record.type] = (linear.records[record.type] || 0) + 1;
    if (record.type === "Schema") schemas.set(record.id, record);
    if (record.type === "Channel") channels.set(record.id, record);
    if (record.type === "Message") {
      const channel = channels.get(record.channelId);
      const schema = schemas.get(channel.schemaId);
      tally(linear.topics, channel, schema ? schema.name : null, record);
      linear.message_count++;
    }
  }
  linear.done = stream.done();
  process.stdout.write(JSON.stringify({ indexed, stream: linear }, null, 1) + "\n");
}

main().catch((error) => {
  process.stderr.write(`read_mcap.cjs: ${error && error.stack ? error.stack : error}\n`);
  process.exit(1);
});
