#!/usr/bin/env node
// The reverse check: writes a file with @mcap/core's McapWriter for our Reader to read.
//   node write_mcap.cjs FILE MODE     MODE: zstd | none | unchunked
// Contents (the C++ test regenerates them): schemas foreign::A..C (encoding omgidl), channels
// foreign/a..c (cdr, metadata {"index": "<n>"}); 600 messages, message i on channel i % 3 with
// sequence i, log time 1e9 + i * 1e6 ns (every 10th one 5 ms earlier), publish time = log time
// - 7, payload of 4 + i % 50 bytes, byte k = (31 i + k) & 0xff.
"use strict";

const fs = require("fs");
const { McapWriter } = require("@mcap/core");
const zstd = require("@foxglove/wasm-zstd");

async function main() {
  const [file, mode] = process.argv.slice(2);
  if (!file || !["zstd", "none", "unchunked"].includes(mode)) {
    throw new Error("usage: write_mcap.cjs FILE zstd|none|unchunked");
  }
  await zstd.isLoaded;
  const fd = fs.openSync(file, "w");
  let position = 0n;
  const writable = {
    write: async (buffer) => {
      fs.writeSync(fd, buffer);
      position += BigInt(buffer.byteLength);
    },
    position: () => position,
  };
  const writer = new McapWriter({
    writable,
    useChunks: mode !== "unchunked",
    chunkSize: 4096,
    compressChunk:
      mode === "zstd"
        ? (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) })
        : undefined,
  });
  await writer.start({ profile: "", library: "@mcap/core test writer" });
  const channels = [];
  for (let c = 0; c < 3; c++) {
    const letter = "ABC"[c];
    const schemaId = await writer.registerSchema({
      name: `foreign::${letter}`,
      encoding: "omgidl",
      data: new TextEncoder().encode(`struct ${letter} { long x; };`),
    });
    channels.push(
      await writer.registerChannel({
        schemaId,
        topic: `foreign/${letter.toLowerCase()}`,
        messageEncoding: "cdr",
        metadata: new Map([["index", String(c)]]),
      }),
    );
  }
  for (let i = 0; i < 600; i++) {
    const data = new Uint8Array(4 + (i % 50));
    for (let k = 0; k < data.length; k++) data[k] = (31 * i + k) & 0xff;
    const logTime = 1000000000n + BigInt(i) * 1000000n - (i % 10 === 0 ? 5000000n : 0n);
    await writer.addMessage({
      channelId: channels[i % 3],
      sequence: i,
      logTime,
      publishTime: logTime - 7n,
      data,
    });
  }
  await writer.end();
  fs.closeSync(fd);
}

main().catch((error) => {
  process.stderr.write(`write_mcap.cjs: ${error && error.stack ? error.stack : error}\n`);
  process.exit(1);
});
