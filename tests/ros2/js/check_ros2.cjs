#!/usr/bin/env node
// Independent check that the bytes sensornet puts on DDS are ROS 2 messages: each one is decoded
// with the ROS 2 message definitions Foxglove ships (@foxglove/rosmsg-msgs-common, every ROS 2
// distro set that holds the type: galactic, humble, iron, jazzy) by @foxglove/rosmsg2-serialization's
// MessageReader, re-encoded with its MessageWriter to the very same bytes (every field, its
// alignment, nothing left over) and compared with the values the C++ test meant to send.
//   node check_ros2.cjs [NPM_DIR] MANIFEST.json
// The packages come from NPM_DIR/node_modules when NPM_DIR is given (as check_viz.cjs), else from
// node's own resolution (NODE_PATH). The manifest, written by the C++ test:
//   {"messages": [{"topic": "/map", "dds_topic": "rt/map", "type": "nav_msgs/msg/OccupancyGrid",
//                  "dds_type": "nav_msgs::msg::dds_::OccupancyGrid_", "file": "map.cdr",
//                  "expect": { ...partial message... }}, ...]}
// file: relative to the manifest's folder, one serialized message as it came off DDS (CDR,
// encapsulation header 00 01 00 00). expect: a partial message; every key must be a field of the
// type and equal the decoded value; nested messages recursively; arrays element for element with
// equal length, or an object {"length": N, "INDEX": value, ...} to check a few elements of a long
// one; integers and booleans and strings exactly, float32/float64 within 1e-6 * max(1, |expected|);
// int64/uint64 as a JSON integer or a decimal string; time/duration as {"sec": S, "nanosec": NS}.
// Exit 0: all good; 1: a problem (each printed as "FAIL <topic>[ (distros)]: <field>: <what>");
// 77: the npm packages are missing (skip); 2: usage.
"use strict";

const fs = require("fs");
const path = require("path");

const SKIP = 77;
const USAGE = 2;

// Distro sets that must hold every type sensornet sends.
const REQUIRED_DISTROS = ["humble", "jazzy"];
const FLOAT_TOL = 1e-6;
// At most this many FAIL lines per message (the rest counted).
const PER_MESSAGE = 20;

const INTEGER_TYPES = new Set(["int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "byte", "char"]);
const FLOAT_TYPES = new Set(["float32", "float64"]);

// ---------------------------------------------------------------------------------------

function loadModules(npmDir) {
  const get = (name) => require(npmDir ? path.join(npmDir, "node_modules", name) : name);
  try {
    return {
      common: get("@foxglove/rosmsg-msgs-common"),
      ros2: get("@foxglove/rosmsg2-serialization"),
      version: (() => {
        try {
          return get("@foxglove/rosmsg-msgs-common/package.json").version;
        } catch {
          return "?";
        }
      })(),
    };
  } catch (error) {
    if (error && error.code === "MODULE_NOT_FOUND") {
      const first = String(error.message).split("\n")[0];
      const where = npmDir ? `in ${npmDir}` : `(NODE_PATH=${process.env.NODE_PATH || ""})`;
      process.stdout.write(`check_ros2: skipped: npm packages missing ${where} (${first}); ` +
        "install them with deploy/install-npm-deps.sh\n");
      process.exit(SKIP);
    }
    throw error;
  }
}

function fmt(v) {
  if (typeof v === "number") return String(v); // the shortest text that reads back the same double
  if (typeof v === "bigint") return v.toString();
  if (v === undefined) return "undefined";
  if (ArrayBuffer.isView(v)) return `${v.constructor.name}(${v.length})`;
  if (Array.isArray(v)) return `array(${v.length})`;
  return JSON.stringify(v);
}

const isPlainObject = (v) => v !== null && typeof v === "object" && !Array.isArray(v) && !ArrayBuffer.isView(v);
const hex = (b) => b.toString(16).padStart(2, "0");

// The ROS 2 distro sets of the package: { short name ("humble"), definitions by "pkg/Type" }.
function distroSets(common) {
  return Object.keys(common)
    .filter((k) => /^ros2[a-z]+$/.test(k) && isPlainObject(common[k]))
    .sort()
    .map((k) => ({ name: k.slice(4), defs: common[k] }));
}

// The definition list of a type in one set: the root first, then every complex type it needs,
// transitively (breadth first), as MessageReader/MessageWriter take it.
function definitionList(set, key) {
  const out = [];
  const seen = new Set();
  const queue = [key];
  seen.add(key);
  while (queue.length) {
    const name = queue.shift();
    const def = set.defs[name];
    if (!def) throw new Error(`${name}${name === key ? "" : ` (needed by ${key})`} is not in the ros2${set.name} set`);
    out.push({ name, definitions: def.definitions });
    for (const f of def.definitions) {
      if (f.isComplex && !seen.has(f.type)) {
        seen.add(f.type);
        queue.push(f.type);
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Partial deep match of expect against the decoded message, typed by the definitions.
// report(field, what) records one problem.

function matchScalar(report, field, type, got, want) {
  if (type === "time" || type === "duration") {
    if (!isPlainObject(want)) return report(field, `expect ${fmt(want)} is not a {"sec", "nanosec"} object (${type})`);
    if (!isPlainObject(got)) return report(field, `decoded ${fmt(got)} is not a ${type}`);
    for (const k of Object.keys(want)) {
      if (k !== "sec" && k !== "nanosec") {
        report(`${field}.${k}`, `not a field of ${type} (ROS 2 ${type} is {sec, nanosec}${k === "nsec" ? "; nsec is ROS 1" : ""})`);
      } else {
        matchScalar(report, `${field}.${k}`, k === "sec" ? "int32" : "uint32", got[k], want[k]);
      }
    }
    return;
  }
  if (type === "string") {
    if (typeof want !== "string") return report(field, `expect ${fmt(want)} is not a string (string field)`);
    if (got !== want) report(field, `${fmt(got)} != ${fmt(want)}`);
    return;
  }
  if (type === "bool") {
    if (typeof want !== "boolean") return report(field, `expect ${fmt(want)} is not true/false (bool field)`);
    if (got !== want) report(field, `${fmt(got)} != ${fmt(want)}`);
    return;
  }
  if (INTEGER_TYPES.has(type)) {
    if (typeof got === "bigint") {
      let w;
      try {
        if (!(typeof want === "string" && /^-?[0-9]+$/.test(want)) && !Number.isSafeInteger(want)) throw new Error();
        w = BigInt(want);
      } catch {
        return report(field, `expect ${fmt(want)} is not an integer (${type} field; a decimal string for large values)`);
      }
      if (got !== w) report(field, `${fmt(got)} != ${fmt(w)}`);
      return;
    }
    if (typeof want !== "number" || !Number.isInteger(want)) return report(field, `expect ${fmt(want)} is not an integer (${type} field)`);
    if (got !== want) report(field, `${fmt(got)} != ${fmt(want)}`);
    return;
  }
  if (FLOAT_TYPES.has(type)) {
    if (typeof want !== "number") return report(field, `expect ${fmt(want)} is not a number (${type} field)`);
    const tol = FLOAT_TOL * Math.max(1, Math.abs(want));
    if (!(typeof got === "number" && Math.abs(got - want) <= tol)) report(field, `${fmt(got)} != ${fmt(want)} (tolerance ${tol.toExponential(1)}, ${type})`);
    return;
  }
  report(field, `type ${type} is not one this checker compares`);
}

// One value of a field's type (an element if the field is an array).
function matchElement(report, defs, field, fdef, got, want) {
  if (fdef.isComplex) matchMessage(report, defs, field, fdef.type, got, want);
  else matchScalar(report, field, fdef.type, got, want);
}

function matchMessage(report, defs, field, type, got, want) {
  if (!isPlainObject(want)) return report(field || "(message)", `expect ${fmt(want)} is not an object (${type})`);
  if (!isPlainObject(got)) return report(field || "(message)", `decoded ${fmt(got)} is not a ${type} message`);
  const def = defs.get(type);
  for (const key of Object.keys(want)) {
    const f = field ? `${field}.${key}` : key;
    const fdef = def.find((d) => d.name === key && !d.isConstant);
    if (!fdef) {
      report(f, `not a field of ${type} (fields: ${def.filter((d) => !d.isConstant).map((d) => d.name).join(", ")})`);
    } else if (!(key in got)) {
      report(f, "missing in the decoded message");
    } else if (fdef.isArray) {
      matchArray(report, defs, f, fdef, got[key], want[key]);
    } else {
      matchElement(report, defs, f, fdef, got[key], want[key]);
    }
  }
}

function matchArray(report, defs, field, fdef, got, want) {
  const kind = `${fdef.type}[${fdef.arrayLength ?? ""}]`;
  if (!Array.isArray(got) && !ArrayBuffer.isView(got)) return report(field, `decoded ${fmt(got)} is not an array (${kind})`);
  if (Array.isArray(want)) {
    if (got.length !== want.length) return report(`${field}.length`, `${got.length} != ${want.length} (${kind})`);
    if (fdef.isComplex) {
      for (let i = 0; i < want.length; i++) matchElement(report, defs, `${field}[${i}]`, fdef, got[i], want[i]);
      return;
    }
    // Primitive arrays: the first differing element and how many differ.
    let first = null;
    let n = 0;
    for (let i = 0; i < want.length; i++) {
      const problems = [];
      matchScalar((f, what) => problems.push([f, what]), `${field}[${i}]`, fdef.type, got[i], want[i]);
      if (problems.length) {
        n++;
        if (!first) first = problems;
      }
    }
    if (first) {
      first.forEach(([f, what], j) => report(f, j === 0 && n > 1 ? `${what} (${n} of ${want.length} elements differ)` : what));
    }
    return;
  }
  if (isPlainObject(want)) {
    // {"length": N, "INDEX": value, ...}: a few elements of a long array.
    for (const key of Object.keys(want)) {
      if (key === "length") {
        if (got.length !== want.length) report(`${field}.length`, `${got.length} != ${fmt(want.length)} (${kind})`);
      } else if (/^(0|[1-9][0-9]*)$/.test(key)) {
        const i = Number(key);
        if (i >= got.length) report(`${field}[${i}]`, `beyond the decoded ${got.length} elements (${kind})`);
        else matchElement(report, defs, `${field}[${i}]`, fdef, got[i], want[key]);
      } else {
        report(`${field}.${key}`, `expect key ${fmt(key)} of an array is neither "length" nor an index (${kind})`);
      }
    }
    return;
  }
  report(field, `expect ${fmt(want)} is neither an array nor {"length", index: value} (${kind})`);
}

// ---------------------------------------------------------------------------------------

// One distro's definitions against one message's bytes; problems via report.
function checkWithSet(M, set, key, data, expect, report) {
  let list;
  try {
    list = definitionList(set, key);
  } catch (error) {
    return report("definition", error.message);
  }
  let reader, writer;
  try {
    reader = new M.ros2.MessageReader(list);
    writer = new M.ros2.MessageWriter(list);
  } catch (error) {
    return report("definition", `rosmsg2-serialization rejects it: ${error.message}`);
  }
  let msg;
  try {
    msg = reader.readMessage(data);
  } catch (error) {
    return report("payload", `MessageReader cannot decode the ${data.length} bytes: ${error.message}`);
  }
  const used = reader.lastReadByteLength();
  if (used < data.length) report("payload", `${data.length - used} byte(s) left after the message (${used} of ${data.length} decoded)`);
  let again;
  try {
    again = writer.writeMessage(msg);
  } catch (error) {
    report("payload", `MessageWriter cannot re-encode the decoded message: ${error.message}`);
    again = null;
  }
  if (again) {
    const n = Math.min(again.length, data.length);
    let i = 0;
    while (i < n && again[i] === data[i]) i++;
    if (i < n) {
      report("payload", `re-encoded with MessageWriter: byte ${i} differs (${hex(again[i])} != the file's ${hex(data[i])}; ` +
        `${again.length} bytes re-encoded, ${data.length} in the file)`);
    } else if (again.length !== data.length) {
      report("payload", `re-encoded with MessageWriter: ${again.length} bytes, the file ${data.length} ` +
        `(identical for the first ${n}; first differing offset ${n})`);
    }
  }
  const defs = new Map(list.map((d) => [d.name, d.definitions]));
  matchMessage(report, defs, "", key, msg, expect);
}

function main() {
  const args = process.argv.slice(2);
  if (args.length < 1 || args.length > 2) {
    process.stderr.write("usage: check_ros2.cjs [NPM_DIR] MANIFEST.json\n");
    process.exit(USAGE);
  }
  const manifestFile = args[args.length - 1];
  const npmDir = args.length === 2 ? path.resolve(args[0]) : null;
  const M = loadModules(npmDir);
  const sets = distroSets(M.common);

  let failed = 0; // FAIL lines
  let failedMessages = 0;
  const fail = (line) => {
    failed++;
    process.stdout.write(`FAIL ${line}\n`);
  };

  for (const d of REQUIRED_DISTROS) {
    if (!sets.some((s) => s.name === d)) fail(`@foxglove/rosmsg-msgs-common: no ros2${d} set (it has ${sets.map((s) => s.name).join(", ") || "none"})`);
  }

  let manifest;
  try {
    manifest = JSON.parse(fs.readFileSync(manifestFile, "utf8"));
  } catch (error) {
    fail(`${manifestFile}: ${error.message}`);
    process.exit(1);
  }
  const messages = manifest && manifest.messages;
  if (!Array.isArray(messages) || messages.length === 0) {
    fail(`${manifestFile}: messages: ${Array.isArray(messages) ? "empty" : "not an array"} (nothing checked)`);
    process.exit(1);
  }
  const dir = path.dirname(path.resolve(manifestFile));

  messages.forEach((entry, index) => {
    const e = isPlainObject(entry) ? entry : {};
    const topic = typeof e.topic === "string" ? e.topic : `messages[${index}]`;
    // FAIL lines of this message: `${field}: ${what}` -> the distros (null: not distro-specific).
    const problems = new Map();
    const add = (distro, field, what) => {
      const k = `${field}: ${what}`;
      if (!problems.has(k)) problems.set(k, new Set());
      if (distro) problems.get(k).add(distro);
    };

    // The manifest entry, DDS names.
    if (!isPlainObject(entry)) add(null, `messages[${index}]`, `not an object: ${fmt(entry)}`);
    if (typeof e.topic !== "string" || !e.topic.startsWith("/")) add(null, "topic", `${fmt(e.topic)} is not a ROS 2 topic name starting with "/"`);
    else if (e.dds_topic !== `rt${e.topic}`) add(null, "dds_topic", `${fmt(e.dds_topic)} != ${fmt(`rt${e.topic}`)} (ROS 2 topics are "rt" + name on DDS)`);
    const m = typeof e.type === "string" ? /^([A-Za-z][A-Za-z0-9_]*)\/msg\/([A-Za-z][A-Za-z0-9_]*)$/.exec(e.type) : null;
    if (!m) add(null, "type", `${fmt(e.type)} is not a ROS 2 message type "pkg/msg/Type"`);
    else if (e.dds_type !== `${m[1]}::msg::dds_::${m[2]}_`) add(null, "dds_type", `${fmt(e.dds_type)} != ${fmt(`${m[1]}::msg::dds_::${m[2]}_`)} (the ROS 2 DDS type name of ${e.type})`);
    if (!isPlainObject(e.expect)) add(null, "expect", `${fmt(e.expect)} is not an object (a partial message; {} to check the layout only)`);

    let data = null;
    if (typeof e.file !== "string" || e.file === "") {
      add(null, "file", `${fmt(e.file)} is not a file name`);
    } else {
      try {
        // A copy in its own ArrayBuffer: CdrReader reads through .buffer, and a pooled Buffer's
        // bytes past this file would let a short message decode.
        data = new Uint8Array(fs.readFileSync(path.resolve(dir, e.file)));
      } catch (error) {
        add(null, "file", error.message);
      }
    }
    if (data) {
      if (data.length < 4) {
        add(null, "payload", `${data.length} bytes: no CDR encapsulation header`);
        data = null;
      } else if (data[0] !== 0x00 || data[1] !== 0x01 || data[2] !== 0x00 || data[3] !== 0x00) {
        const pad = data[3] & 0x03;
        const wirePadded = data[0] === 0x00 && data[1] === 0x01 && data[2] === 0x00 && data[3] === pad &&
          data.length % 4 === 0 && data.length >= 4 + pad && data.subarray(data.length - pad).every((b) => b === 0);
        add(null, "payload", `encapsulation header ${[...data.subarray(0, 4)].map(hex).join(" ")}, not 00 01 00 00 (CDR little-endian, no options)` +
          (wirePadded ? `; its options say the last ${pad} byte(s) are RTPS padding: write the sample with the padding taken off (unpad_from_wire)` : ""));
      }
    }

    const used = [];
    const key = m ? `${m[1]}/${m[2]}` : null;
    const withType = key ? sets.filter((s) => s.defs[key]) : [];
    if (key) {
      if (withType.length === 0) add(null, "type", `${e.type} is in none of the ROS 2 sets of @foxglove/rosmsg-msgs-common (${sets.map((s) => s.name).join(", ")})`);
      for (const d of REQUIRED_DISTROS) {
        if (withType.length && sets.some((s) => s.name === d) && !withType.some((s) => s.name === d)) add(null, "type", `${e.type} is not in the ros2${d} set`);
      }
    }
    if (data) {
      for (const set of withType) {
        used.push(set.name);
        const expect = isPlainObject(e.expect) ? e.expect : {};
        try {
          checkWithSet(M, set, key, data, expect, (field, what) => add(set.name, field, what));
        } catch (error) {
          add(set.name, "check", `unexpected: ${error.stack || error}`);
        }
      }
    }

    const distros = used.length ? ` (${used.join(", ")})` : "";
    if (problems.size === 0) {
      process.stdout.write(`ok ${topic} ${e.type}${distros}: ${data.length} bytes\n`);
      return;
    }
    failedMessages++;
    let shown = 0;
    for (const [k, ds] of problems) {
      if (shown++ >= PER_MESSAGE) break;
      // Named by distro only when not every distro checked had it.
      const which = ds.size && ds.size < used.length ? ` (${[...ds].join(", ")})` : "";
      fail(`${topic}${which}: ${k}`);
    }
    if (problems.size > PER_MESSAGE) {
      failed += problems.size - PER_MESSAGE;
      process.stdout.write(`FAIL ${topic}: ... and ${problems.size - PER_MESSAGE} more problem(s)\n`);
    }
  });

  process.stdout.write(`check_ros2: ${manifestFile}: ${messages.length} message(s) checked with ros2 sets ` +
    `${sets.map((s) => s.name).join(", ")} of @foxglove/rosmsg-msgs-common ${M.version}: ` +
    `${messages.length - failedMessages} ok, ${failedMessages} failed\n`);
  process.exit(failed > 0 ? 1 : 0);
}

try {
  main();
} catch (error) {
  process.stderr.write(`check_ros2.cjs: ${error && error.stack ? error.stack : error}\n`);
  process.exit(1);
}
