#!/usr/bin/env node
// A Foxglove client against a live server of the Foxglove WebSocket protocol
// (foxglove.websocket.v1), with the client Foxglove itself uses: @foxglove/ws-protocol's
// FoxgloveClient over the `ws` package. Every TOPIC must be advertised (encoding cdr, schema
// ros2msg or omgidl) and one message of each must decode: ros2msg with @foxglove/rosmsg (ros2)
// and @foxglove/rosmsg2-serialization, omgidl with @foxglove/omgidl-parser and
// @foxglove/omgidl-serialization (as tests/viz/js/check_viz.cjs does).
//   node ws_check.cjs NPM_DIR URL TOPIC...
//   node ws_check.cjs --garbage NPM_DIR URL
//   node ws_check.cjs --stall NPM_DIR URL TOPIC
// NPM_DIR holds node_modules installed from tests/mcap/js/package-lock.json
// (deploy/install-npm-deps.sh). One JSON line per event on stdout:
//   {"event":"serverInfo","name":...,"capabilities":[...]}
//   {"event":"advertised","topics":[every advertised topic, sorted]}   (once all TOPICs are)
//   {"event":"message","topic":...,"schemaName":...,"timestamp":"<ns>","message":{...}}
//   {"event":"done"}
// In "message", every array or typed array of more than 16 elements is {"length":n,"sum":s},
// shorter typed arrays are plain arrays, BigInts and non-finite numbers are strings.
// --garbage: after serverInfo, sends the text frame "this is not json {" and a binary frame of
// 7 random bytes, then prints {"event":"closed","code":N} when the server closes (exit 0);
// a server that keeps the connection is waited for (the caller's timeout decides).
// Exit 0: all good; 1: a problem ({"event":"error","message":...} on stdout, the same on
// stderr); 77: the npm packages are missing (skip); 2: usage. No timeout of its own.
"use strict";

const crypto = require("crypto");
const path = require("path");

const SKIP = 77;
const SUBPROTOCOL = "foxglove.websocket.v1";
const SUMMARY_OVER = 16;
const SCHEMA_ENCODINGS = new Set(["ros2msg", "omgidl"]);

function emit(obj) {
  process.stdout.write(JSON.stringify(obj) + "\n");
}

let socket = null;  // the ws WebSocket, so a failure can drop it

function fail(what) {
  emit({ event: "error", message: what });
  process.stderr.write(`ws_check: FAIL: ${what}\n`);
  if (socket) {
    try {
      socket.terminate();
    } catch (_) {
      // exiting anyway
    }
  }
  process.exit(1);
}

function loadModules(npmDir, garbage) {
  const get = (name) => require(path.join(npmDir, "node_modules", name));
  try {
    const M = { ws: get("ws") };
    if (!garbage) {
      M.wsProtocol = get("@foxglove/ws-protocol");
      M.rosmsg = get("@foxglove/rosmsg");
      M.ros2 = get("@foxglove/rosmsg2-serialization");
      M.idlParser = get("@foxglove/omgidl-parser");
      M.idlSer = get("@foxglove/omgidl-serialization");
    }
    return M;
  } catch (error) {
    if (error && error.code === "MODULE_NOT_FOUND") {
      const first = String(error.message).split("\n")[0];
      process.stdout.write(`ws_check: skipped: npm packages missing in ${npmDir} (${first}); ` +
        "install them with deploy/install-npm-deps.sh\n");
      process.exit(SKIP);
    }
    throw error;
  }
}

// ---------------------------------------------------------------------------------------
// Decoded messages as JSON.

function jsonNumber(v) {
  return Number.isFinite(v) ? v : String(v);
}

function summary(arr) {
  let sum = 0;
  for (const v of arr) {
    if (typeof v === "number") sum += v;
    else if (typeof v === "bigint") sum += Number(v);
  }
  return { length: arr.length, sum: jsonNumber(sum) };
}

function toJson(v) {
  if (typeof v === "bigint") return v.toString();
  if (typeof v === "number") return jsonNumber(v);
  if (v === null || typeof v !== "object") return v;
  if (ArrayBuffer.isView(v) && !(v instanceof DataView)) {
    if (v.length > SUMMARY_OVER) return summary(v);
    return Array.from(v, toJson);
  }
  if (Array.isArray(v)) {
    if (v.length > SUMMARY_OVER) return summary(v);
    return v.map(toJson);
  }
  const out = {};
  for (const [k, x] of Object.entries(v)) out[k] = toJson(x);
  return out;
}

// ---------------------------------------------------------------------------------------
// Decoders, one per subscribed channel.

function makeDecoder(M, ch) {
  if (typeof ch.schema !== "string" || ch.schema.length === 0) {
    throw new Error(`${ch.topic}: channel ${ch.id} has no schema text`);
  }
  if (ch.schemaEncoding === "ros2msg") {
    let defs;
    try {
      defs = M.rosmsg.parse(ch.schema, { ros2: true });
    } catch (error) {
      throw new Error(`${ch.topic}: ros2msg schema ${ch.schemaName}: @foxglove/rosmsg parse (ros2) failed: ${error.message}`);
    }
    const names = new Set(defs.map((d) => d.name).filter(Boolean));
    for (const d of defs) {
      for (const f of d.definitions) {
        if (f.isComplex && !names.has(f.type)) {
          throw new Error(`${ch.topic}: ros2msg schema ${ch.schemaName}: ${d.name || "root"}.${f.name}: type ${f.type} is not defined in the schema text`);
        }
      }
    }
    let reader;
    try {
      reader = new M.ros2.MessageReader(defs);
    } catch (error) {
      throw new Error(`${ch.topic}: ros2msg schema ${ch.schemaName}: rosmsg2-serialization rejects it: ${error.message}`);
    }
    return (data) => {
      const msg = reader.readMessage(data);
      const used = reader.lastReadByteLength();
      const left = data.length - used;
      if (left > 0) {
        const padding = left < 4 && data.length % 4 === 0 && data.subarray(used).every((b) => b === 0);
        if (!padding) {
          throw new Error(`${left} bytes left after the message (${used} of ${data.length} decoded; only zero padding to 4 bytes is allowed)`);
        }
      }
      return msg;
    };
  }
  // omgidl (the encodings were checked on advertise)
  let reader;
  try {
    const defs = M.idlParser.parseIDL(ch.schema);
    reader = new M.idlSer.MessageReader(ch.schemaName, defs);
  } catch (error) {
    throw new Error(`${ch.topic}: omgidl schema ${ch.schemaName}: ${error.message}`);
  }
  return (data) => reader.readMessage(data);
}

// ---------------------------------------------------------------------------------------

function usage() {
  process.stderr.write("usage: ws_check.cjs NPM_DIR URL TOPIC...\n" +
    "       ws_check.cjs --garbage NPM_DIR URL\n" +
    "       ws_check.cjs --stall NPM_DIR URL TOPIC\n");
  process.exit(2);
}

function errorText(event) {
  const e = event && (event.error || event);
  if (!e) return "unknown error";
  return e.message || e.code || String(e);
}

function connect(M, url) {
  try {
    return new M.ws.WebSocket(url, [SUBPROTOCOL]);
  } catch (error) {
    fail(`cannot connect to ${JSON.stringify(url)}: ${error.message}`);
  }
}

function garbageMain(M, url) {
  const ws = connect(M, url);
  socket = ws;
  let sent = false;
  ws.on("error", (error) => {
    if (!sent) fail(`connection to ${url}: ${errorText(error)}`);
    process.stderr.write(`ws_check: after the garbage: ${errorText(error)}\n`);
  });
  ws.on("open", () => {
    if (ws.protocol !== SUBPROTOCOL) fail(`server agreed on subprotocol ${JSON.stringify(ws.protocol)}, not ${SUBPROTOCOL}`);
  });
  ws.on("message", (data, isBinary) => {
    if (sent) return;
    if (isBinary) fail("a binary frame before serverInfo");
    let msg;
    try {
      msg = JSON.parse(data.toString("utf8"));
    } catch (error) {
      fail(`first text frame is not JSON: ${error.message}`);
    }
    if (!msg || msg.op !== "serverInfo") fail(`first frame has op ${JSON.stringify(msg && msg.op)}, not "serverInfo"`);
    emit({ event: "serverInfo", name: msg.name, capabilities: msg.capabilities });
    sent = true;
    const ignore = () => {};  // the server may close after the first one
    ws.send("this is not json {", { binary: false }, ignore);
    ws.send(crypto.randomBytes(7), { binary: true }, ignore);
  });
  ws.on("close", (code, reason) => {
    if (!sent) fail(`server closed the connection before serverInfo (code ${code}${reason.length ? `, ${reason.toString("utf8")}` : ""})`);
    emit({ event: "closed", code });
    process.exit(0);
  });
}

// --stall: a client that subscribes to TOPIC and then stops reading (its socket paused): what
// the server sends it piles up in the kernel's buffers and then in the server's queue for it.
// Prints {"event":"stalled"} once subscribed and waits to be killed.
function stallMain(M, url, topic) {
  const ws = connect(M, url);
  socket = ws;
  let subscribed = false;
  ws.on("error", (error) => fail(`connection to ${url}: ${errorText(error)}`));
  ws.on("message", (data, isBinary) => {
    if (isBinary || subscribed) return;
    let msg;
    try {
      msg = JSON.parse(data.toString("utf8"));
    } catch (error) {
      fail(`a text frame is not JSON: ${error.message}`);
    }
    if (!msg || msg.op !== "advertise") return;
    const ch = msg.channels.find((c) => c.topic === topic);
    if (!ch) return;
    subscribed = true;
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: ch.id }] }), () => {
      ws._socket.pause();
      // A socket that is not read keeps no event loop alive: this does, until the kill.
      setInterval(() => {}, 1 << 30);
      emit({ event: "stalled", topic });
    });
  });
  ws.on("close", (code) => fail(`server closed the stalled connection (code ${code})`));
}

function checkMain(M, url, topics) {
  const { FoxgloveClient } = M.wsProtocol;
  if (FoxgloveClient.SUPPORTED_SUBPROTOCOL !== SUBPROTOCOL) {
    fail(`@foxglove/ws-protocol speaks ${FoxgloveClient.SUPPORTED_SUBPROTOCOL}, not ${SUBPROTOCOL}`);
  }
  // FoxgloveClient takes the socket as it is: the subprotocol is the socket's to ask for.
  const ws = connect(M, url);
  socket = ws;
  const client = new FoxgloveClient({ ws });

  const wanted = new Set(topics);
  const channels = new Map();  // id -> channel
  const subs = new Map();      // subscription id -> { topic, channel, decode }
  const subscribedTopic = new Map();  // topic -> subscription id (live)
  const decoded = new Set();   // topics with their message
  let serverInfo = false;
  let advertisedPrinted = false;
  let finished = false;

  const channelFor = (topic) => {
    for (const ch of channels.values()) if (ch.topic === topic) return ch;
    return null;
  };

  const finish = () => {
    finished = true;
    for (const id of subscribedTopic.values()) client.unsubscribe(id);
    subscribedTopic.clear();
    emit({ event: "done" });
    ws.once("close", () => process.exit(0));
    client.close();
    // The closing handshake is the server's to answer; a server that does not is not waited on.
    setTimeout(() => process.exit(0), 2000).unref();
  };

  const update = () => {
    if (finished || !serverInfo) return;
    if (!advertisedPrinted) {
      for (const t of wanted) if (!channelFor(t)) return;
      advertisedPrinted = true;
      const all = [...new Set([...channels.values()].map((c) => c.topic))].sort();
      emit({ event: "advertised", topics: all });
    }
    for (const t of wanted) {
      if (decoded.has(t) || subscribedTopic.has(t)) continue;
      const ch = channelFor(t);
      if (!ch) continue;  // unadvertised since: subscribed again when it comes back
      let decode;
      try {
        decode = makeDecoder(M, ch);
      } catch (error) {
        fail(error.message);
      }
      const id = client.subscribe(ch.id);
      subs.set(id, { topic: t, channel: ch, decode });
      subscribedTopic.set(t, id);
    }
  };

  client.on("error", (error) => {
    if (finished) return;
    fail(serverInfo ? errorText(error) : `connection to ${url}: ${errorText(error)}`);
  });
  client.on("open", () => {
    if (ws.protocol !== SUBPROTOCOL) fail(`server agreed on subprotocol ${JSON.stringify(ws.protocol)}, not ${SUBPROTOCOL}`);
  });
  client.on("close", (event) => {
    if (finished) return;
    const reason = event && event.reason ? `, ${event.reason}` : "";
    const waiting = [...wanted].filter((t) => !decoded.has(t));
    fail(`server closed the connection before done (code ${event && event.code}${reason}); ` +
      `${serverInfo ? "" : "no serverInfo; "}no message yet on: ${waiting.join(", ")}`);
  });
  client.on("serverInfo", (info) => {
    if (serverInfo) {
      process.stderr.write("ws_check: note: a second serverInfo\n");
      return;
    }
    serverInfo = true;
    emit({ event: "serverInfo", name: info.name, capabilities: info.capabilities });
    update();
  });
  client.on("status", (s) => {
    process.stderr.write(`ws_check: server status (level ${s.level}): ${s.message}\n`);
  });
  client.on("advertise", (list) => {
    if (!Array.isArray(list)) fail("advertise without a channels array");
    for (const ch of list) {
      if (!ch || typeof ch.id !== "number" || typeof ch.topic !== "string") {
        fail(`advertise: malformed channel ${JSON.stringify(ch)}`);
      }
      if (ch.encoding !== "cdr") {
        fail(`channel ${ch.id} (${ch.topic}): encoding ${JSON.stringify(ch.encoding)}, not "cdr"`);
      }
      if (!SCHEMA_ENCODINGS.has(ch.schemaEncoding)) {
        fail(`channel ${ch.id} (${ch.topic}): schemaEncoding ${JSON.stringify(ch.schemaEncoding)}, not "ros2msg" or "omgidl"`);
      }
      if (channels.has(ch.id)) process.stderr.write(`ws_check: note: channel ${ch.id} advertised again\n`);
      channels.set(ch.id, ch);
    }
    update();
  });
  client.on("unadvertise", (ids) => {
    for (const id of ids || []) {
      channels.delete(id);
      // A subscription of a removed channel is gone on the server too.
      for (const [subId, sub] of subs) {
        if (sub.channel.id === id && subscribedTopic.get(sub.topic) === subId) subscribedTopic.delete(sub.topic);
      }
    }
    update();
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    if (finished) return;
    const sub = subs.get(subscriptionId);
    if (!sub) fail(`a message for subscription ${subscriptionId}, which this client never made`);
    if (decoded.has(sub.topic)) return;
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    let msg;
    try {
      msg = sub.decode(bytes);
    } catch (error) {
      fail(`${sub.topic} (${sub.channel.schemaEncoding} ${sub.channel.schemaName}): message of ${bytes.length} bytes does not decode: ${error.message}`);
    }
    decoded.add(sub.topic);
    emit({
      event: "message",
      topic: sub.topic,
      schemaName: sub.channel.schemaName,
      timestamp: timestamp.toString(),
      message: toJson(msg),
    });
    if (decoded.size === wanted.size) finish();
  });
}

function main() {
  const args = process.argv.slice(2);
  const garbage = args[0] === "--garbage";
  const stall = args[0] === "--stall";
  if (garbage || stall) args.shift();
  const [npmDirArg, url, ...topics] = args;
  if (!npmDirArg || !url) usage();
  if (garbage ? topics.length > 0 : stall ? topics.length !== 1 : topics.length === 0) usage();
  const M = loadModules(path.resolve(npmDirArg), garbage || stall);
  if (garbage) garbageMain(M, url);
  else if (stall) stallMain(M, url, topics[0]);
  else checkMain(M, url, topics);
}

try {
  main();
} catch (error) {
  fail(error && error.stack ? error.stack : String(error));
}
