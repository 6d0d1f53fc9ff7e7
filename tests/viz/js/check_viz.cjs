#!/usr/bin/env node
// Independent check of an MCAP file's visualisation channels (docs/foxglove.md) with the
// libraries Foxglove itself reads them with: every viz schema must be ros2msg with a name
// Foxglove's 3D panel knows, parse with @foxglove/rosmsg (ros2) and every message decode with
// @foxglove/rosmsg2-serialization; the raw sensornet channels are decoded from their OMG IDL
// schemas with @foxglove/omgidl-serialization, and every viz message must hold the values of
// the raw message it was made from (written at the same log time, right after it).
//   node check_viz.cjs NPM_DIR FILE.mcap
// NPM_DIR holds node_modules installed from tests/mcap/js/package-lock.json
// (deploy/install-npm-deps.sh). Exit 0: all good; 1: a problem (each named by channel,
// message index, log time and field); 77: the npm packages are missing (skip); 2: usage.
"use strict";

const fs = require("fs");
const path = require("path");

const SKIP = 77;

// ---------------------------------------------------------------------------------------
// The spec (docs/foxglove.md).

const SCHEMA = {
  grid: "nav_msgs/msg/OccupancyGrid",
  scan: "sensor_msgs/msg/LaserScan",
  path: "nav_msgs/msg/Path",
  pose: "geometry_msgs/msg/PoseWithCovarianceStamped",
  scene: "foxglove_msgs/msg/SceneUpdate",
  tf: "tf2_msgs/msg/TFMessage",
};
const ALLOWED_SCHEMAS = new Set(Object.values(SCHEMA));

const RAW = {
  globalMap: "sensornet/fusion/global_map",
  robotMap: "sensornet/robot/map",
  localMap: "sensornet/sensor/local_map",
  robotScan: "sensornet/robot/scan",
  sensorScan: "sensornet/sensor/scan",
  trajectory: "sensornet/robot/trajectory",
  sensorPose: "sensornet/fusion/sensor_pose",
  robotPose: "sensornet/robot/pose",
  odom: "sensornet/robot/odom",
};
const RAW_SOURCES = new Set(Object.values(RAW));

// What a viz topic is: its kind (the checks), schema, the raw topics it is made from and the
// sensor id in its name.
function classify(topic) {
  const fixed = {
    "/map": { kind: "grid", sources: [RAW.globalMap] },
    "/robot/map": { kind: "grid", sources: [RAW.robotMap] },
    "/robot/scan": { kind: "scan", sources: [RAW.robotScan] },
    "/robot/path": { kind: "path", sources: [RAW.trajectory] },
    "/sensors/scene": { kind: "scene", sources: [RAW.sensorPose] },
    "/tf": { kind: "tf", sources: [RAW.robotPose, RAW.odom, RAW.sensorPose] },
    "/tf_static": { kind: "tf_static", sources: [RAW.robotScan, RAW.sensorScan] },
  }[topic];
  if (fixed) return { ...fixed, schema: SCHEMA[fixed.kind === "tf_static" ? "tf" : fixed.kind] };
  const m = /^\/sensors\/(.+)\/(local_map|scan|pose)$/.exec(topic);
  if (!m) return null;
  const kind = { local_map: "grid", scan: "scan", pose: "pose" }[m[2]];
  const source = { local_map: RAW.localMap, scan: RAW.sensorScan, pose: RAW.sensorPose }[m[2]];
  return { kind, schema: SCHEMA[kind], sources: [source], sensor: m[1] };
}

// Channels the caller's fixture must hold (at least one message each).
const REQUIRED = [
  ["/map", (t) => t === "/map"],
  ["/tf", (t) => t === "/tf"],
  ["/sensors/*/pose", (t) => /^\/sensors\/.+\/pose$/.test(t)],
  ["/sensors/scene", (t) => t === "/sensors/scene"],
  ["/robot/path", (t) => t === "/robot/path"],
  ["/robot/scan", (t) => t === "/robot/scan"],
  ["/sensors/*/local_map", (t) => /^\/sensors\/.+\/local_map$/.test(t)],
];

const ANGLE_TOL = 1e-9;
const ANGLE_MAX_TOL = 1e-6;
const COMPOSE_TOL = 1e-9;
// Odometry messages the converter keeps to pair a robot pose with (viz_converter.cpp).
const ODOM_HELD = 256;
const stampNs = (t) => BigInt(t.sec) * 1000000000n + BigInt(t.nanosec);

// ---------------------------------------------------------------------------------------
// Problems: each names channel, message index, log time and field; at most PER_KEY per
// (channel, field), the rest counted.

const PER_KEY = 5;
const problems = [];
const problemCounts = new Map();
let problemTotal = 0;

function problem(where, field, what) {
  problemTotal++;
  const key = `${where.topic}\0${field}`;
  const n = (problemCounts.get(key) || 0) + 1;
  problemCounts.set(key, n);
  if (n <= PER_KEY) {
    const at = where.index === undefined ? "" : ` #${where.index} (log time ${where.logTime})`;
    problems.push(`${where.topic}${at}: ${field}: ${what}`);
  }
}

function fmt(v) {
  if (typeof v === "number") return Number.isInteger(v) ? String(v) : v.toPrecision(17);
  if (typeof v === "bigint") return v.toString();
  if (typeof v === "string") return JSON.stringify(v);
  return JSON.stringify(v);
}

function rawName(entry) {
  return `${entry.topic} #${entry.index} (log time ${entry.logTime})`;
}

// Checks that return whether they held.
function eq(where, field, got, want, rawEntry) {
  if (Object.is(got, want) || got === want) return true;
  problem(where, field, `${fmt(got)} != ${fmt(want)}${rawEntry ? ` of ${rawName(rawEntry)}` : ""}`);
  return false;
}

function near(where, field, got, want, tol, rawEntry) {
  if (typeof got === "number" && Math.abs(got - want) <= tol) return true;
  problem(where, field, `${fmt(got)} != ${fmt(want)} (tolerance ${tol})${rawEntry ? ` of ${rawName(rawEntry)}` : ""}`);
  return false;
}

function wrap(a) {
  return Math.atan2(Math.sin(a), Math.cos(a));
}

function nearAngle(where, field, got, want, tol, rawEntry) {
  const d = Math.abs(wrap(got - want));
  if (d <= tol) return true;
  problem(where, field, `${fmt(got)} != ${fmt(want)} (wrapped difference ${d.toExponential(3)} > ${tol})${rawEntry ? ` of ${rawName(rawEntry)}` : ""}`);
  return false;
}

function eqStamp(where, field, got, want, rawEntry) {
  if (got && want && got.sec === want.sec && got.nanosec === want.nanosec) return true;
  problem(where, field, `${fmt(got)} != ${fmt(want)}${rawEntry ? ` of ${rawName(rawEntry)}` : ""}`);
  return false;
}

// Element for element, Object.is (bit-exact up to NaN payloads, -0 != +0).
function eqArray(where, field, got, want, rawEntry) {
  if (!got || got.length !== want.length) {
    problem(where, field, `length ${got ? got.length : got} != ${want.length}${rawEntry ? ` of ${rawName(rawEntry)}` : ""}`);
    return false;
  }
  for (let i = 0; i < want.length; i++) {
    if (!Object.is(got[i], want[i])) {
      problem(where, `${field}[${i}]`, `${fmt(got[i])} != ${fmt(want[i])}${rawEntry ? ` of ${rawName(rawEntry)}` : ""}`);
      return false;
    }
  }
  return true;
}

function yawOf(q) {
  return Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

// A rotation about z only, unit length; returns its yaw.
function planarQuaternion(where, field, q) {
  eq(where, `${field}.x`, q.x, 0);
  eq(where, `${field}.y`, q.y, 0);
  near(where, `${field} norm`, Math.hypot(q.x, q.y, q.z, q.w), 1, 1e-9);
  return yawOf(q);
}

// A 3D pose (position + orientation) that must be the 2D pose p.
function checkPose(where, field, pose, p, rawEntry, posField = "position", rotField = "orientation") {
  eq(where, `${field}.${posField}.x`, pose[posField].x, p.x, rawEntry);
  eq(where, `${field}.${posField}.y`, pose[posField].y, p.y, rawEntry);
  eq(where, `${field}.${posField}.z`, pose[posField].z, 0, rawEntry);
  const yaw = planarQuaternion(where, `${field}.${rotField}`, pose[rotField]);
  nearAngle(where, `${field}.${rotField} (yaw)`, yaw, p.theta, ANGLE_TOL, rawEntry);
}

// ---------------------------------------------------------------------------------------

function loadModules(npmDir) {
  const get = (name) => require(path.join(npmDir, "node_modules", name));
  try {
    return {
      mcap: get("@mcap/core"),
      zstd: get("@foxglove/wasm-zstd"),
      lz4: get("@foxglove/wasm-lz4"),
      rosmsg: get("@foxglove/rosmsg"),
      ros2: get("@foxglove/rosmsg2-serialization"),
      idlParser: get("@foxglove/omgidl-parser"),
      idlSer: get("@foxglove/omgidl-serialization"),
    };
  } catch (error) {
    if (error && error.code === "MODULE_NOT_FOUND") {
      const first = String(error.message).split("\n")[0];
      process.stdout.write(`check_viz: skipped: npm packages missing in ${npmDir} (${first}); ` +
        "install them with deploy/install-npm-deps.sh\n");
      process.exit(SKIP);
    }
    throw error;
  }
}

const textDecoder = new TextDecoder();

// The decoder of a viz channel: schema parsed with @foxglove/rosmsg (ros2), every complex type
// it names defined, a MessageReader and a MessageWriter (the re-encoding check).
function vizDecoder(M, where, schema) {
  let defs;
  try {
    defs = M.rosmsg.parse(textDecoder.decode(schema.data), { ros2: true });
  } catch (error) {
    problem(where, "schema", `@foxglove/rosmsg parse (ros2) failed: ${error.message}`);
    return null;
  }
  const names = new Set(defs.map((d) => d.name).filter(Boolean));
  let ok = true;
  for (const d of defs) {
    for (const f of d.definitions) {
      if (f.isComplex && !names.has(f.type)) {
        problem(where, "schema", `${d.name || "root"}.${f.name}: type ${f.type} is not defined in the schema text`);
        ok = false;
      }
    }
  }
  if (!ok) return null;
  try {
    return { reader: new M.ros2.MessageReader(defs), writer: new M.ros2.MessageWriter(defs) };
  } catch (error) {
    problem(where, "schema", `rosmsg2-serialization rejects it: ${error.message}`);
    return null;
  }
}

// Decodes one viz message: CDR little-endian encapsulation, no bytes left but zero padding to 4,
// and re-encoding the decoded value with MessageWriter gives the same bytes.
function decodeViz(where, dec, data) {
  if (data.length < 4) {
    problem(where, "payload", `${data.length} bytes: no CDR encapsulation header`);
    return null;
  }
  if (data[0] !== 0x00 || data[1] !== 0x01) {
    problem(where, "payload", `encapsulation ${data[0].toString(16).padStart(2, "0")} ${data[1].toString(16).padStart(2, "0")}, not 00 01 (CDR little-endian)`);
    return null;
  }
  let msg;
  try {
    msg = dec.reader.readMessage(data);
  } catch (error) {
    problem(where, "payload", `MessageReader: ${error.message}`);
    return null;
  }
  const used = dec.reader.lastReadByteLength();
  const left = data.length - used;
  if (left > 0) {
    const padding = left < 4 && data.length % 4 === 0 && data.subarray(used).every((b) => b === 0);
    if (!padding) {
      problem(where, "payload", `${left} bytes left after the message (${used} of ${data.length} decoded; only zero padding to 4 bytes is allowed)`);
    }
  }
  let again;
  try {
    again = dec.writer.writeMessage(msg);
  } catch (error) {
    problem(where, "payload", `MessageWriter cannot re-encode the decoded message: ${error.message}`);
    return msg;
  }
  const body = data.subarray(4, used);
  const body2 = again.subarray(4, again.length);
  if (body2.length !== body.length) {
    problem(where, "payload", `re-encoded with MessageWriter: ${body2.length + 4} bytes, the message's ${used}`);
  } else {
    for (let i = 0; i < body.length; i++) {
      if (body[i] !== body2[i]) {
        problem(where, "payload", `re-encoded with MessageWriter: byte ${i + 4} differs (${body2[i]} != ${body[i]})`);
        break;
      }
    }
  }
  return msg;
}

// The decoder of a raw channel: its omgidl schema with @foxglove/omgidl-serialization.
function rawDecoder(M, where, schema) {
  if (schema.encoding !== "omgidl") {
    problem(where, "schema", `encoding ${fmt(schema.encoding)}, not "omgidl" (docs/mcap.md)`);
    return null;
  }
  try {
    const defs = M.idlParser.parseIDL(textDecoder.decode(schema.data));
    const reader = new M.idlSer.MessageReader(schema.name, defs);
    const states = new Map();
    const enumDef = defs.find((d) => /(^|::)RegistrationState$/.test(d.name));
    if (enumDef) {
      for (const c of enumDef.definitions) {
        if (c.isConstant) states.set(Number(c.value), c.name.replace(/^REGISTRATION_/, "").toLowerCase());
      }
    }
    return { reader, states };
  } catch (error) {
    problem(where, "schema", `omgidl ${schema.name}: ${error.message}`);
    return null;
  }
}

// ---------------------------------------------------------------------------------------

async function main() {
  const [npmDirArg, file] = process.argv.slice(2);
  if (!npmDirArg || !file) {
    process.stderr.write("usage: check_viz.cjs NPM_DIR FILE.mcap\n");
    process.exit(2);
  }
  const npmDir = path.resolve(npmDirArg);
  const M = loadModules(npmDir);
  await M.zstd.isLoaded;
  await M.lz4.isLoaded;
  const decompressHandlers = {
    zstd: (buffer, size) => M.zstd.decompress(buffer, Number(size)),
    lz4: (buffer, size) => M.lz4(buffer, Number(size)),
  };

  const schemas = new Map();
  const channels = new Map(); // id -> { record, topic, viz?, raw? }
  const vizTopics = new Map(); // topic -> { count, decoded, schemaName, info }
  const rawCounts = new Map();
  const fileCounts = new Map();
  let messageCount = 0;

  // The raw side, in file order.
  let lastRaw = null; // the newest raw message of any topic: { topic, logTime, index }
  const latest = new Map(); // `${topic}\0${id}` -> entry (decoded)
  const latestLocked = new Map(); // sensor id -> estimate entry
  let latestOdom = null;
  let latestRobotPose = null;
  const recentOdoms = []; // the last ODOM_HELD, as the converter holds them
  const sensorIds = new Set();
  const robotScanFrames = new Set();
  const sensorScanFrames = new Map(); // sensor id -> Set(frame)
  const staticSeen = new Set(); // `${parent}\0${child}` in /tf_static
  const wanted = []; // raw entries and the viz outputs each must get

  function rawEntry(channel, record, index, msg) {
    const topic = channel.topic;
    let id = "";
    if (topic === RAW.localMap) id = msg.map_id;
    else if (topic === RAW.sensorScan || topic === RAW.sensorPose) id = msg.sensor_id;
    const entry = { topic, index, logTime: record.logTime, msg, id, want: new Set() };
    latest.set(`${topic}\0${id}`, entry);
    switch (topic) {
      case RAW.globalMap: entry.want.add("/map"); break;
      case RAW.robotMap: entry.want.add("/robot/map"); break;
      case RAW.localMap: entry.want.add(`/sensors/${id}/local_map`); sensorIds.add(id); break;
      case RAW.robotScan:
        entry.want.add("/robot/scan");
        robotScanFrames.add(msg.header.frame_id);
        break;
      case RAW.sensorScan: {
        entry.want.add(`/sensors/${id}/scan`);
        sensorIds.add(id);
        if (!sensorScanFrames.has(id)) sensorScanFrames.set(id, new Set());
        sensorScanFrames.get(id).add(msg.header.frame_id);
        break;
      }
      case RAW.trajectory: entry.want.add("/robot/path"); break;
      case RAW.sensorPose: {
        sensorIds.add(id);
        entry.state = channel.raw.states.get(Number(msg.state));
        if (entry.state === undefined) entry.state = `state ${msg.state}`;
        // An unregistered sensor's pose means nothing: the scene shows it, no pose channel.
        if (entry.state !== "unregistered") entry.want.add(`/sensors/${id}/pose`);
        entry.want.add("/sensors/scene");
        if (entry.state === "locked") {
          entry.want.add(`/tf map -> ${id}`);
          latestLocked.set(id, entry);
        }
        break;
      }
      case RAW.odom:
        entry.want.add("/tf odom -> base_link");
        latestOdom = entry;
        recentOdoms.push(entry);
        if (recentOdoms.length > ODOM_HELD) recentOdoms.shift();
        break;
      case RAW.robotPose: {
        // The odometry of the pose's time (docs/foxglove.md): the newest of those held whose
        // stamp is not after the pose's, else the oldest held.
        const t = stampNs(msg.header.stamp);
        let at = recentOdoms.length ? recentOdoms[0] : null;
        for (const od of recentOdoms) if (stampNs(od.msg.header.stamp) <= t) at = od;
        entry.odomBefore = at;
        if (at) entry.want.add("/tf map -> odom");
        latestRobotPose = entry;
        break;
      }
      default: break;
    }
    if (entry.want.size) wanted.push(entry);
    return entry;
  }

  // The raw message a viz message was made from: the newest of `topic` (and id), which must
  // have the viz message's log time.
  function pair(where, topic, id, output) {
    const entry = latest.get(`${topic}\0${id}`);
    if (!entry) {
      problem(where, "source", `no ${topic} message${id ? ` of ${fmt(id)}` : ""} before it`);
      return null;
    }
    if (entry.logTime !== where.logTimeBig) {
      problem(where, "source", `the newest ${topic}${id ? ` of ${fmt(id)}` : ""} before it is ${rawName(entry)}: not at its log time`);
      return null;
    }
    if (output !== undefined) use(where, entry, output);
    return entry;
  }

  function use(where, entry, output) {
    if (entry.want.has(output)) entry.want.delete(output);
    else problem(where, "source", `${rawName(entry)} already has its ${output} (or should have none)`);
  }

  // Written right after its raw message: the newest raw message in the file before it is
  // one of its sources, at its log time (and, when given, the one it was paired with).
  function rightAfter(where, sources, entry) {
    if (!lastRaw) {
      problem(where, "order", "no raw message before it");
      return;
    }
    if (!sources.includes(lastRaw.topic) || lastRaw.logTime !== where.logTimeBig ||
        (entry && lastRaw !== entry)) {
      problem(where, "order", `not right after the raw message it was made from${entry ? ` (${rawName(entry)})` : ""}: the raw message before it is ${rawName(lastRaw)}`);
    }
  }

  // ---- the checks of each kind ----

  function checkGrid(where, info, msg) {
    const id = where.topic === "/map" || where.topic === "/robot/map" ? "" : info.sensor;
    const e = pair(where, info.sources[0], id, where.topic);
    rightAfter(where, info.sources, e);
    if (!e) return;
    const r = e.msg;
    eqStamp(where, "header.stamp", msg.header.stamp, r.header.stamp, e);
    eq(where, "header.frame_id", msg.header.frame_id, r.header.frame_id, e);
    if (where.topic === "/robot/map") eq(where, "header.frame_id (docs: map)", msg.header.frame_id, "map");
    if (info.sensor !== undefined) eq(where, "header.frame_id (docs: the sensor id)", msg.header.frame_id, info.sensor);
    eqStamp(where, "info.map_load_time", msg.info.map_load_time, r.header.stamp, e);
    eq(where, "info.resolution", msg.info.resolution, Math.fround(r.resolution), e);
    eq(where, "info.width", msg.info.width, r.width, e);
    eq(where, "info.height", msg.info.height, r.height, e);
    const o = msg.info.origin;
    eq(where, "info.origin.position.x", o.position.x, r.origin.x, e);
    eq(where, "info.origin.position.y", o.position.y, r.origin.y, e);
    eq(where, "info.origin.position.z", o.position.z, 0, e);
    eq(where, "info.origin.orientation.x", o.orientation.x, 0, e);
    eq(where, "info.origin.orientation.y", o.orientation.y, 0, e);
    near(where, "info.origin.orientation.z", o.orientation.z, Math.sin(r.origin.theta / 2), ANGLE_TOL, e);
    near(where, "info.origin.orientation.w", o.orientation.w, Math.cos(r.origin.theta / 2), ANGLE_TOL, e);
    eqArray(where, "data", msg.data, r.data, e);
  }

  function checkScan(where, info, msg) {
    const id = where.topic === "/robot/scan" ? "" : info.sensor;
    const e = pair(where, info.sources[0], id, where.topic);
    rightAfter(where, info.sources, e);
    if (!e) return;
    const r = e.msg;
    eqStamp(where, "header.stamp", msg.header.stamp, r.header.stamp, e);
    eq(where, "header.frame_id", msg.header.frame_id, r.header.frame_id, e);
    for (const f of ["angle_min", "angle_increment", "time_increment", "scan_time", "range_min", "range_max"]) {
      eq(where, f, msg[f], r[f], e);
    }
    const n = r.ranges.length;
    near(where, "angle_max", msg.angle_max, r.angle_min + (n - 1) * r.angle_increment, ANGLE_MAX_TOL, e);
    eqArray(where, "ranges", msg.ranges, r.ranges, e);
    eqArray(where, "intensities", msg.intensities, r.intensities, e);
  }

  function checkPath(where, info, msg) {
    const e = pair(where, RAW.trajectory, "", where.topic);
    rightAfter(where, info.sources, e);
    if (!e) return;
    const r = e.msg;
    eqStamp(where, "header.stamp", msg.header.stamp, r.header.stamp, e);
    eq(where, "header.frame_id", msg.header.frame_id, r.header.frame_id, e);
    eq(where, "header.frame_id (docs: map)", msg.header.frame_id, "map");
    if (!eq(where, "poses.length", msg.poses.length, r.poses.length, e)) return;
    for (let i = 0; i < r.poses.length; i++) {
      const p = msg.poses[i];
      eqStamp(where, `poses[${i}].header.stamp`, p.header.stamp, r.poses[i].stamp, e);
      eq(where, `poses[${i}].header.frame_id`, p.header.frame_id, r.header.frame_id, e);
      checkPose(where, `poses[${i}].pose`, p.pose, r.poses[i].pose, e);
    }
  }

  function checkPoseCov(where, info, msg) {
    const e = pair(where, RAW.sensorPose, info.sensor, where.topic);
    rightAfter(where, info.sources, e);
    if (!e) return;
    const r = e.msg;
    eqStamp(where, "header.stamp", msg.header.stamp, r.header.stamp, e);
    eq(where, "header.frame_id (docs: map)", msg.header.frame_id, "map");
    checkPose(where, "pose.pose", msg.pose.pose, r.pose.pose, e);
    const cov = msg.pose.covariance;
    if (!eq(where, "pose.covariance.length", cov.length, 36)) return;
    const at = [0, 1, 5];
    for (let row = 0; row < 6; row++) {
      for (let col = 0; col < 6; col++) {
        const i = at.indexOf(row);
        const j = at.indexOf(col);
        const want = i >= 0 && j >= 0 ? r.pose.covariance[3 * i + j] : 0;
        eq(where, `pose.covariance[${6 * row + col}] (row ${row}, col ${col})`, cov[6 * row + col], want, e);
      }
    }
  }

  function checkScene(where, info, msg) {
    if (!eq(where, "entities.length", msg.entities.length, 1)) {
      rightAfter(where, info.sources, null);
      return;
    }
    const ent = msg.entities[0];
    const e = pair(where, RAW.sensorPose, ent.id, where.topic);
    rightAfter(where, info.sources, e);
    if (!e) return;
    const r = e.msg;
    eq(where, "entities[0].id", ent.id, r.sensor_id, e);
    eq(where, "entities[0].frame_id", ent.frame_id, "map");
    eqStamp(where, "entities[0].timestamp", ent.timestamp, r.header.stamp, e);
    eqStamp(where, "entities[0].lifetime (docs: 0)", ent.lifetime, { sec: 0, nanosec: 0 });
    const state = e.state;
    if (ent.arrows.length === 0) {
      if (state !== "unregistered") problem(where, "entities[0].arrows", `none, for a ${state} estimate (${rawName(e)})`);
    } else if (eq(where, "entities[0].arrows.length", ent.arrows.length, 1)) {
      checkPose(where, "entities[0].arrows[0].pose", ent.arrows[0].pose, r.pose.pose, e);
    }
    if (ent.texts.length === 0) {
      problem(where, "entities[0].texts", "no text label");
    } else {
      const text = ent.texts[0].text;
      if (!text.startsWith(r.sensor_id) || !text.toLowerCase().includes(state)) {
        problem(where, "entities[0].texts[0].text", `${fmt(text)} does not start with ${fmt(r.sensor_id)} and name the state ${fmt(state)} (${rawName(e)})`);
      }
    }
    const meta = new Map(ent.metadata.map((kv) => [kv.key, kv.value]));
    for (const key of ["state", "reason", "fit_score"]) {
      if (!meta.has(key)) problem(where, "entities[0].metadata", `no ${fmt(key)} (docs: state, reason, fit_score)`);
    }
    if (meta.has("state") && !meta.get("state").toLowerCase().includes(state)) {
      problem(where, "entities[0].metadata state", `${fmt(meta.get("state"))} != ${fmt(state)} of ${rawName(e)}`);
    }
    if (meta.has("reason")) eq(where, "entities[0].metadata reason", meta.get("reason"), r.reason, e);
    if (meta.has("fit_score")) {
      const v = Number(meta.get("fit_score"));
      if (!(Math.abs(v - r.fit_score) <= 5e-4)) {
        problem(where, "entities[0].metadata fit_score", `${fmt(meta.get("fit_score"))} != ${fmt(r.fit_score)} of ${rawName(e)}`);
      }
    }
  }

  function checkTf(where, info, msg) {
    rightAfter(where, info.sources, null);
    if (msg.transforms.length === 0) problem(where, "transforms", "empty");
    msg.transforms.forEach((t, i) => {
      const f = `transforms[${i}]`;
      const parent = t.header.frame_id;
      const child = t.child_frame_id;
      const tr = t.transform.translation;
      const q = t.transform.rotation;
      eq(where, `${f}.transform.translation.z`, tr.z, 0);
      const yaw = planarQuaternion(where, `${f}.transform.rotation`, q);
      if (parent === "map" && sensorIds.has(child)) {
        const e = latestLocked.get(child);
        if (!e) {
          problem(where, `${f} (map -> ${child})`, `${fmt(child)} has no locked estimate before it`);
          return;
        }
        if (e.logTime === where.logTimeBig) use(where, e, `/tf map -> ${child}`);
        const p = e.msg.pose.pose;
        eqStamp(where, `${f}.header.stamp`, t.header.stamp, e.msg.header.stamp, e);
        eq(where, `${f}.transform.translation.x (map -> ${child})`, tr.x, p.x, e);
        eq(where, `${f}.transform.translation.y (map -> ${child})`, tr.y, p.y, e);
        nearAngle(where, `${f}.transform.rotation yaw (map -> ${child})`, yaw, p.theta, ANGLE_TOL, e);
      } else if (parent === "odom" && child === "base_link") {
        const e = latestOdom;
        if (!e) {
          problem(where, `${f} (odom -> base_link)`, "no odometry before it");
          return;
        }
        if (e.logTime === where.logTimeBig) use(where, e, "/tf odom -> base_link");
        const p = e.msg.pose.pose;
        eqStamp(where, `${f}.header.stamp`, t.header.stamp, e.msg.header.stamp, e);
        eq(where, `${f}.transform.translation.x (odom -> base_link)`, tr.x, p.x, e);
        eq(where, `${f}.transform.translation.y (odom -> base_link)`, tr.y, p.y, e);
        nearAngle(where, `${f}.transform.rotation yaw (odom -> base_link)`, yaw, p.theta, ANGLE_TOL, e);
      } else if (parent === "map" && child === "odom") {
        const e = latestRobotPose;
        if (!e || e.logTime !== where.logTimeBig) {
          problem(where, `${f} (map -> odom)`, `no ${RAW.robotPose} at its log time${e ? ` (the newest is ${rawName(e)})` : ""}`);
          return;
        }
        use(where, e, "/tf map -> odom");
        eqStamp(where, `${f}.header.stamp`, t.header.stamp, e.msg.header.stamp, e);
        const o = e.odomBefore;
        if (!o) {
          problem(where, `${f} (map -> odom)`, `no odometry before ${rawName(e)}`);
          return;
        }
        const composed = (odom) => {
          const b = odom.msg.pose.pose;
          const c = Math.cos(yaw), s = Math.sin(yaw);
          return { x: tr.x + c * b.x - s * b.y, y: tr.y + s * b.x + c * b.y, theta: yaw + b.theta };
        };
        const want = e.msg.pose.pose;
        const fits = (m) => Math.abs(m.x - want.x) <= COMPOSE_TOL && Math.abs(m.y - want.y) <= COMPOSE_TOL &&
          Math.abs(wrap(m.theta - want.theta)) <= COMPOSE_TOL;
        const m = composed(o);
        if (!fits(m)) {
          const other = recentOdoms.slice().reverse().find((od) => fits(composed(od)));
          problem(where, `${f} (map -> odom) ∘ (odom -> base_link of ${rawName(o)})`,
            `(${fmt(m.x)}, ${fmt(m.y)}, ${fmt(wrap(m.theta))}) != robot pose (${fmt(want.x)}, ${fmt(want.y)}, ${fmt(want.theta)}) of ${rawName(e)} (tolerance ${COMPOSE_TOL})` +
            (other ? `; it fits ${rawName(other)} (stamp ${other.msg.header.stamp.sec}.${String(other.msg.header.stamp.nanosec).padStart(9, "0")}) instead` : ""));
        }
      } else {
        problem(where, `${f}`, `${fmt(parent)} -> ${fmt(child)} is none of map -> odom, odom -> base_link, map -> <sensor id> (docs/foxglove.md)`);
      }
    });
  }

  function checkTfStatic(where, info, msg) {
    rightAfter(where, info.sources, null);
    if (msg.transforms.length === 0) problem(where, "transforms", "empty");
    msg.transforms.forEach((t, i) => {
      const f = `transforms[${i}]`;
      const parent = t.header.frame_id;
      const child = t.child_frame_id;
      const okPair = (parent === "base_link" && robotScanFrames.has(child)) ||
        (sensorScanFrames.has(parent) && sensorScanFrames.get(parent).has(child));
      if (!okPair) {
        problem(where, f, `${fmt(parent)} -> ${fmt(child)} is neither base_link -> <a robot scan frame> nor <sensor id> -> <its scan frame> seen before it`);
      }
      if (parent === child) problem(where, f, `${fmt(parent)} -> itself`);
      staticSeen.add(`${parent}\0${child}`);
      const tr = t.transform.translation;
      const q = t.transform.rotation;
      eq(where, `${f}.transform.translation.x`, tr.x, 0);
      eq(where, `${f}.transform.translation.y`, tr.y, 0);
      eq(where, `${f}.transform.translation.z`, tr.z, 0);
      eq(where, `${f}.transform.rotation.x`, q.x, 0);
      eq(where, `${f}.transform.rotation.y`, q.y, 0);
      eq(where, `${f}.transform.rotation.z`, q.z, 0);
      eq(where, `${f}.transform.rotation.w`, q.w, 1);
    });
  }

  const CHECKS = { grid: checkGrid, scan: checkScan, path: checkPath, pose: checkPoseCov, scene: checkScene, tf: checkTf, tf_static: checkTfStatic };

  function setupChannel(record) {
    const topic = record.topic;
    const ch = { record, topic };
    const schema = record.schemaId === 0 ? undefined : schemas.get(record.schemaId);
    const where = { topic };
    if (topic.startsWith("sensornet/")) {
      if (RAW_SOURCES.has(topic)) {
        if (!schema) problem(where, "schema", `none (schema id ${record.schemaId})`);
        else if (record.messageEncoding !== "cdr") problem(where, "message encoding", `${fmt(record.messageEncoding)}, not "cdr"`);
        else ch.raw = rawDecoder(M, where, schema);
        ch.rawSource = true;
      }
      return ch;
    }
    const info = classify(topic);
    const v = vizTopics.get(topic) || { count: 0, decoded: 0, schemaName: schema ? schema.name : null };
    vizTopics.set(topic, v);
    ch.vizState = v;
    if (!info) {
      problem(where, "topic", "not a visualisation channel of docs/foxglove.md (raw channels are sensornet/...)");
      return ch;
    }
    ch.info = info;
    if (!schema) {
      problem(where, "schema", `none (schema id ${record.schemaId})`);
      return ch;
    }
    let ok = true;
    if (schema.encoding !== "ros2msg") {
      problem(where, "schema encoding", `${fmt(schema.encoding)}, not "ros2msg"`);
      ok = false;
    }
    if (!ALLOWED_SCHEMAS.has(schema.name)) {
      problem(where, "schema name", `${fmt(schema.name)} is not one the 3D panel draws by name (${[...ALLOWED_SCHEMAS].join(", ")})`);
      ok = false;
    } else if (schema.name !== info.schema) {
      problem(where, "schema name", `${fmt(schema.name)}, not ${fmt(info.schema)}`);
      ok = false;
    }
    if (record.messageEncoding !== "cdr") {
      problem(where, "message encoding", `${fmt(record.messageEncoding)}, not "cdr"`);
      ok = false;
    }
    const dec = vizDecoder(M, where, schema);
    if (ok && dec) ch.viz = dec;
    return ch;
  }

  // ---- one linear pass, in file order ----
  const stream = new M.mcap.McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(fs.readFileSync(file));
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Schema") {
      schemas.set(record.id, record);
    } else if (record.type === "Channel") {
      if (!channels.has(record.id)) channels.set(record.id, setupChannel(record));
    } else if (record.type === "Message") {
      messageCount++;
      const ch = channels.get(record.channelId);
      if (!ch) {
        problem({ topic: `channel ${record.channelId}` }, "channel", "a message before its Channel record");
        continue;
      }
      const topic = ch.topic;
      const index = fileCounts.get(topic) || 0;
      fileCounts.set(topic, index + 1);
      if (topic.startsWith("sensornet/")) {
        rawCounts.set(topic, index + 1);
        const entry = { topic, index, logTime: record.logTime };
        if (ch.raw) {
          let msg;
          try {
            msg = ch.raw.reader.readMessage(record.data);
          } catch (error) {
            problem({ topic, index, logTime: record.logTime }, "payload", `omgidl MessageReader: ${error.message}`);
          }
          lastRaw = msg ? rawEntry(ch, record, index, msg) : entry;
        } else {
          lastRaw = entry;
        }
        continue;
      }
      const v = ch.vizState;
      v.count++;
      if (!ch.viz) continue;
      const where = { topic, index, logTime: record.logTime.toString(), logTimeBig: record.logTime };
      const msg = decodeViz(where, ch.viz, record.data);
      if (!msg) continue;
      v.decoded++;
      try {
        CHECKS[ch.info.kind](where, ch.info, msg);
      } catch (error) {
        problem(where, "check", `unexpected shape: ${error.stack || error}`);
      }
    }
  }
  if (!stream.done()) problem({ topic: file }, "file", "the MCAP stream did not end with its footer (truncated?)");

  // ---- the index agrees (what Foxglove reads through) ----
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
  const indexedCounts = new Map();
  try {
    const reader = await M.mcap.McapIndexedReader.Initialize({ readable, decompressHandlers });
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      const topic = reader.channelsById.get(message.channelId).topic;
      indexedCounts.set(topic, (indexedCounts.get(topic) || 0) + 1);
    }
    for (const topic of new Set([...fileCounts.keys(), ...indexedCounts.keys()])) {
      if ((fileCounts.get(topic) || 0) !== (indexedCounts.get(topic) || 0)) {
        problem({ topic }, "index", `${indexedCounts.get(topic) || 0} messages read through the index, ${fileCounts.get(topic) || 0} in the file`);
      }
    }
  } catch (error) {
    problem({ topic: file }, "index", `McapIndexedReader: ${error.message}`);
  } finally {
    fs.closeSync(fd);
  }

  // ---- every raw message got its viz messages ----
  const missing = new Map(); // `${raw topic}\0${output}` -> { n, first }
  for (const e of wanted) {
    for (const out of e.want) {
      const key = `${e.topic}\0${out}`;
      const m = missing.get(key) || { n: 0, first: e, out };
      m.n++;
      missing.set(key, m);
    }
  }
  for (const m of missing.values()) {
    const state = m.first.state !== undefined ? ` (state ${m.first.state})` : "";
    problem({ topic: m.out.startsWith("/tf") ? "/tf" : m.out }, "missing",
      `${m.n} ${m.first.topic} message(s) (of ${rawCounts.get(m.first.topic)} in the file) have no ${m.out} right after them; the first: ${rawName(m.first)}${state}`);
  }
  // ---- /tf_static covers every scan frame ----
  for (const f of robotScanFrames) {
    if (f !== "base_link" && !staticSeen.has(`base_link\0${f}`)) problem({ topic: "/tf_static" }, "missing", `no base_link -> ${fmt(f)} (the robot's scan frame)`);
  }
  for (const [id, frames] of sensorScanFrames) {
    for (const f of frames) {
      if (f !== id && !staticSeen.has(`${id}\0${f}`)) problem({ topic: "/tf_static" }, "missing", `no ${fmt(id)} -> ${fmt(f)} (the sensor's scan frame)`);
    }
  }

  // ---- summary ----
  const out = [];
  out.push(`check_viz: ${file}: ${messageCount} messages, ${channels.size} channels, ${vizTopics.size} visualisation topics`);
  for (const [topic, v] of [...vizTopics].sort()) {
    out.push(`  ${topic.padEnd(32)} ${String(v.schemaName).padEnd(44)} ${v.decoded}/${v.count} decoded`);
  }
  out.push("raw sources: " + [...rawCounts].filter(([t]) => RAW_SOURCES.has(t)).sort()
    .map(([t, n]) => `${t} ${n}`).join(", "));
  const names = [...new Set([...vizTopics.values()].map((v) => v.schemaName))].sort();
  out.push(`viz schema names: ${names.join(", ")}`);
  const absent = REQUIRED.filter(([, has]) => ![...vizTopics].some(([t, v]) => has(t) && v.count > 0)).map(([n]) => n);
  if (absent.length) {
    out.push(`missing channels: ${absent.join(", ")}`);
    for (const n of absent) problem({ topic: n }, "channel", "no message (required)");
  } else {
    out.push("required channels: all present");
  }
  process.stdout.write(out.join("\n") + "\n");
  if (problemTotal > 0) {
    const shown = problems.length;
    process.stdout.write(`FAIL: ${problemTotal} problem(s)${shown < problemTotal ? ` (${shown} shown, at most ${PER_KEY} per channel and field)` : ""}:\n`);
    for (const p of problems) process.stdout.write(`  ${p}\n`);
    process.exit(1);
  }
  process.stdout.write("OK\n");
}

main().catch((error) => {
  process.stderr.write(`check_viz.cjs: ${error && error.stack ? error.stack : error}\n`);
  process.exit(1);
});
