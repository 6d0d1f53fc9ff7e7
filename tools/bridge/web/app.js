// sensornet's live page: the raw `sensornet/...` channels of sensornet-bridge over the
// Foxglove WebSocket protocol (foxglove.websocket.v1), decoded by cdr.js, drawn on one canvas
// (global map, robot and its path, sensors with their 2σ ellipses) beside a table of node
// health. No framework, no build step.
//   page served by the bridge:   ws://<the page's host>
//   ?ws=ws://127.0.0.1:8765:      another bridge (a page served from elsewhere)
// Test hooks: window.sensornet (see the end of this file).
"use strict";

(function () {
  const C = window.SensornetCdr;
  const SUBPROTOCOL = "foxglove.websocket.v1";
  const STALE_MS = 3000;       // a node without a status for longer is stale
  const RETRY_MS = 2000;       // between connection attempts
  const TICK_MS = 500;         // staleness and "seen" re-check
  const OP_MESSAGE_DATA = 0x01;
  const FREE_UPTO = 25;        // cell values (0..100) drawn as free
  const OCCUPIED_FROM = 65;    // and as occupied

  const COLORS = {
    background: "#dde1e6",
    unknown: [169, 174, 180],
    free: [251, 251, 248],
    occupied: [34, 38, 43],
    robot: "#1565c0",
    path: "rgba(43, 125, 233, 0.85)",
    state: {
      locked: "#1e9e48",
      searching: "#e0a000",
      displaced: "#d3302f",
      unregistered: "#8c939b",
    },
  };

  // What the page reads: topic -> the type's decoder and what to do with a message.
  const TOPICS = {
    "sensornet/fusion/global_map": { type: "OccupancyGrid", decode: C.decodeOccupancyGrid, on: onGlobalMap },
    "sensornet/robot/map": { type: "OccupancyGrid", decode: C.decodeOccupancyGrid, on: onRobotMap },
    "sensornet/robot/pose": { type: "RobotPose", decode: C.decodeRobotPose, on: onRobotPose },
    "sensornet/robot/trajectory": { type: "Trajectory", decode: C.decodeTrajectory, on: onTrajectory },
    "sensornet/fusion/sensor_pose": { type: "SensorPoseEstimate", decode: C.decodeSensorPoseEstimate, on: onSensorPose },
    "sensornet/status": { type: "NodeStatus", decode: C.decodeNodeStatus, on: onStatus },
  };

  const $ = (id) => document.getElementById(id);
  const canvas = $("map");
  const ctx = canvas.getContext("2d");

  // ---------------------------------------------------------------------------------------
  // State.

  const state = {
    url: wsUrl(),
    connection: "connecting",  // connecting | connected | disconnected
    retryAt: 0,
    serverName: "",
    serverStatus: "",
    frames: 0,
    decodeErrors: 0,
    lastDecodeError: "",
    globalMaps: new Map(),  // map_id -> { msg, at }
    robotMaps: new Map(),
    robots: new Map(),       // robot_id -> RobotPose
    trajectories: new Map(), // robot_id -> Trajectory
    sensors: new Map(),      // sensor_id -> SensorPoseEstimate
    nodes: new Map(),        // node_id -> { msg, at (performance.now() at receipt), row }
  };

  // What the last frame drew (the test hooks report these).
  const drawn = {
    map: null,      // { source, id, width, height, resolution, origin }
    view: null,     // { s, ox, oy } canvas px = (ox + s x, oy - s y)
    robots: [],     // [{ id, x, y, theta }]
    pathPoints: 0,
    sensors: {},    // id -> state
    renders: 0,
  };

  // ---------------------------------------------------------------------------------------
  // Connection.

  function wsUrl() {
    const q = new URLSearchParams(location.search).get("ws");
    if (q) return q;
    if (location.host) return `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}`;
    return "ws://127.0.0.1:8765";
  }

  let ws = null;
  let channels = new Map();      // channel id -> channel
  let subs = new Map();          // subscription id -> { topic, channelId, handler }
  let subscribedChannels = new Set();
  let nextSubId = 1;

  function connect() {
    channels = new Map();
    subs = new Map();
    subscribedChannels = new Set();
    setConnection("connecting");
    let sock;
    try {
      sock = new WebSocket(state.url, [SUBPROTOCOL]);
    } catch (error) {
      state.serverStatus = `cannot connect: ${error.message}`;
      retryLater();
      return;
    }
    ws = sock;
    sock.binaryType = "arraybuffer";
    sock.onopen = () => {
      if (sock !== ws) return;
      if (sock.protocol !== SUBPROTOCOL) {
        state.serverStatus = `server speaks ${JSON.stringify(sock.protocol)}, not ${SUBPROTOCOL}`;
        sock.close();
        return;
      }
      setConnection("connected");
    };
    sock.onmessage = (event) => {
      if (sock !== ws) return;
      try {
        if (typeof event.data === "string") onText(event.data);
        else onBinary(event.data);
      } catch (error) {
        // Whatever went wrong with one message stays with it.
        noteDecodeError(`handler: ${error && error.message ? error.message : error}`);
      }
    };
    sock.onclose = () => {
      if (sock !== ws) return;
      ws = null;
      retryLater();
    };
    sock.onerror = () => {};  // a close follows
  }

  function retryLater() {
    setConnection("disconnected");
    state.retryAt = performance.now() + RETRY_MS;
    setTimeout(connect, RETRY_MS);
  }

  function setConnection(c) {
    state.connection = c;
    updateHeader();
  }

  function send(obj) {
    if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(obj));
  }

  function onText(text) {
    let msg;
    try {
      msg = JSON.parse(text);
    } catch (_) {
      noteDecodeError("a text frame that is not JSON");
      return;
    }
    if (!msg || typeof msg !== "object") return;
    switch (msg.op) {
      case "serverInfo":
        state.serverName = typeof msg.name === "string" ? msg.name : "";
        updateHeader();
        break;
      case "advertise":
        if (Array.isArray(msg.channels)) for (const ch of msg.channels) advertised(ch);
        break;
      case "unadvertise":
        if (Array.isArray(msg.channelIds)) for (const id of msg.channelIds) unadvertised(id);
        break;
      case "status":
        state.serverStatus = typeof msg.message === "string" ? msg.message : "";
        updateHeader();
        break;
      default:
        break;
    }
  }

  function advertised(ch) {
    if (!ch || typeof ch.id !== "number" || typeof ch.topic !== "string") return;
    channels.set(ch.id, ch);
    const t = TOPICS[ch.topic];
    if (!t || subscribedChannels.has(ch.id)) return;
    if (ch.encoding !== "cdr") return;
    const name = String(ch.schemaName || "");
    if (!name.endsWith(`::${t.type}`) && !name.endsWith(`/${t.type}`)) return;
    const id = nextSubId++;
    subs.set(id, { topic: ch.topic, channelId: ch.id, handler: t });
    subscribedChannels.add(ch.id);
    send({ op: "subscribe", subscriptions: [{ id, channelId: ch.id }] });
  }

  function unadvertised(channelId) {
    channels.delete(channelId);
    subscribedChannels.delete(channelId);
    for (const [id, s] of subs) if (s.channelId === channelId) subs.delete(id);
  }

  function onBinary(buf) {
    if (!(buf instanceof ArrayBuffer) || buf.byteLength < 1) {
      noteDecodeError("an empty binary frame");
      return;
    }
    const bytes = new Uint8Array(buf);
    if (bytes[0] !== OP_MESSAGE_DATA) return;  // another binary op: not one the page reads
    state.frames++;
    headerSoon();
    if (bytes.length < 13) {
      noteDecodeError(`a message frame of ${bytes.length} bytes (13 at least)`);
      return;
    }
    const view = new DataView(buf);
    const subId = view.getUint32(1, true);
    const sub = subs.get(subId);
    if (!sub) return;  // unsubscribed since (or never ours)
    let msg;
    try {
      msg = sub.handler.decode(bytes.subarray(13));
    } catch (error) {
      noteDecodeError(`${sub.topic}: ${error && error.message ? error.message : error}`);
      return;
    }
    sub.handler.on(msg);
  }

  function noteDecodeError(what) {
    state.decodeErrors++;
    state.lastDecodeError = what;
    if (state.decodeErrors <= 20) console.warn(`sensornet page: ${what}`);
    headerSoon();
  }

  // The header's counts, at most every 200 ms.
  let headerTimer = null;
  function headerSoon() {
    if (headerTimer !== null) return;
    headerTimer = setTimeout(() => {
      headerTimer = null;
      updateHeader();
    }, 200);
  }

  // ---------------------------------------------------------------------------------------
  // Messages.

  function onGlobalMap(m) {
    state.globalMaps.set(m.map_id, { msg: m, at: performance.now() });
    invalidate();
  }

  function onRobotMap(m) {
    state.robotMaps.set(m.map_id, { msg: m, at: performance.now() });
    invalidate();
  }

  function onRobotPose(m) {
    const p = m.pose.pose;
    if (![p.x, p.y, p.theta].every(Number.isFinite)) return;
    state.robots.set(m.robot_id, m);
    invalidate();
  }

  function onTrajectory(m) {
    state.trajectories.set(m.robot_id, m);
    invalidate();
  }

  function onSensorPose(m) {
    state.sensors.set(m.sensor_id, m);
    updateSensorTable();
    invalidate();
  }

  function onStatus(m) {
    let n = state.nodes.get(m.node_id);
    if (!n) {
      n = { msg: m, at: 0, row: makeNodeRow(m.node_id) };
      state.nodes.set(m.node_id, n);
      placeNodeRows();
    }
    n.msg = m;
    n.at = performance.now();
    fillNodeRow(n);
    refreshStaleness();
  }

  // ---------------------------------------------------------------------------------------
  // The map image: one pixel per cell, row 0 = the grid's row 0 (flipped when drawn).

  let mapCache = { msg: null, image: null, known: null };

  function currentMap() {
    const pick = (maps) => {
      let best = null;
      for (const e of maps.values()) if (!best || e.at > best.at) best = e;
      return best;
    };
    const g = pick(state.globalMaps);
    if (g) return { source: "global", msg: g.msg };
    const r = pick(state.robotMaps);
    if (r) return { source: "robot", msg: r.msg };
    return null;
  }

  // The grid as an image, and the cell box of its known cells (null: none known).
  function mapImage(m) {
    if (mapCache.msg === m) return mapCache;
    const { width, height, data } = m;
    const img = document.createElement("canvas");
    img.width = Math.max(1, width);
    img.height = Math.max(1, height);
    const ictx = img.getContext("2d");
    const pixels = ictx.createImageData(img.width, img.height);
    const out = pixels.data;
    const [ur, ug, ub] = COLORS.unknown;
    const [fr, fg, fb] = COLORS.free;
    const [or, og, ob] = COLORS.occupied;
    let i0 = width, i1 = -1, j0 = height, j1 = -1;
    for (let j = 0, idx = 0; j < height; ++j) {
      for (let i = 0; i < width; ++i, ++idx) {
        const v = data[idx];
        const k = idx * 4;
        if (v < 0 || v > 100) {
          out[k] = ur; out[k + 1] = ug; out[k + 2] = ub;
        } else {
          // ROS's map_server thresholds: up to 25 free, from 65 occupied, a blend between.
          const t = Math.min(1, Math.max(0, (v - FREE_UPTO) / (OCCUPIED_FROM - FREE_UPTO)));
          out[k] = fr + (or - fr) * t;
          out[k + 1] = fg + (og - fg) * t;
          out[k + 2] = fb + (ob - fb) * t;
          if (i < i0) i0 = i;
          if (i > i1) i1 = i;
          if (j < j0) j0 = j;
          if (j > j1) j1 = j;
        }
        out[k + 3] = 255;
      }
    }
    ictx.putImageData(pixels, 0, 0);
    const known = i1 < 0 ? null : { i0, i1: i1 + 1, j0, j1: j1 + 1 };
    mapCache = { msg: m, image: img, known };
    return mapCache;
  }

  // The world coordinates of the cell-box corners (i, j) of a grid (default: the whole grid).
  function mapCorners(m, box) {
    const b = box || { i0: 0, i1: m.width, j0: 0, j1: m.height };
    const c = Math.cos(m.origin.theta);
    const s = Math.sin(m.origin.theta);
    const r = m.resolution;
    return [[b.i0, b.j0], [b.i1, b.j0], [b.i1, b.j1], [b.i0, b.j1]].map(([i, j]) => [
      m.origin.x + r * (c * i - s * j),
      m.origin.y + r * (s * i + c * j),
    ]);
  }

  // ---------------------------------------------------------------------------------------
  // Drawing: only on requestAnimationFrame, only after a change.

  let framePending = false;

  function invalidate() {
    if (framePending) return;
    framePending = true;
    requestAnimationFrame(() => {
      framePending = false;
      try {
        render();
      } catch (error) {
        console.error("sensornet page: drawing failed", error);
      }
    });
  }

  // The view: the map's known part (all of it while nothing is known), the robots and the
  // placed sensors, fitted to the canvas keeping the aspect; world y up.
  function fitView(map, W, H) {
    const margin = Math.round(Math.min(W, H) * 0.04) + 10;
    const pts = [];
    if (map) {
      const known = mapImage(map).known;
      pts.push(...mapCorners(map, known));
      for (const r of state.robots.values()) pts.push([r.pose.pose.x, r.pose.pose.y]);
      for (const e of state.sensors.values()) if (hasPose(e)) pts.push([e.pose.pose.x, e.pose.pose.y]);
    }
    if (!pts.length) {
      const s = 40 * (window.devicePixelRatio || 1);  // 40 px per metre around the origin
      return { s, ox: W / 2, oy: H / 2 };
    }
    const xs = pts.map((p) => p[0]);
    const ys = pts.map((p) => p[1]);
    const x0 = Math.min(...xs), x1 = Math.max(...xs);
    const y0 = Math.min(...ys), y1 = Math.max(...ys);
    const bw = Math.max(x1 - x0, 1);
    const bh = Math.max(y1 - y0, 1);
    const s = Math.max(1e-6, Math.min((W - 2 * margin) / bw, (H - 2 * margin) / bh));
    const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    return { s, ox: W / 2 - s * cx, oy: H / 2 + s * cy };
  }

  function toCanvas(view, x, y) {
    return { x: view.ox + view.s * x, y: view.oy - view.s * y };
  }

  function render() {
    drawn.renders++;
    const dpr = window.devicePixelRatio || 1;
    const W = Math.max(1, Math.round(canvas.clientWidth * dpr));
    const H = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== W || canvas.height !== H) {
      canvas.width = W;
      canvas.height = H;
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = COLORS.background;
    ctx.fillRect(0, 0, W, H);

    const cur = currentMap();
    const map = cur ? cur.msg : null;
    const view = fitView(map, W, H);
    drawn.view = view;

    if (map) {
      const img = mapImage(map).image;
      const c = Math.cos(map.origin.theta), s = Math.sin(map.origin.theta);
      const k = view.s * map.resolution;
      // cell (i, j) -> canvas: the origin pose, the cell size, the view, y flipped.
      ctx.setTransform(k * c, -k * s, -k * s, -k * c,
        view.ox + view.s * map.origin.x, view.oy - view.s * map.origin.y);
      ctx.imageSmoothingEnabled = false;
      ctx.drawImage(img, 0, 0);
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      // The grid's outline, so its extent shows against the background.
      ctx.strokeStyle = "rgba(29, 35, 41, 0.35)";
      ctx.lineWidth = 1 * dpr;
      ctx.beginPath();
      mapCorners(map).forEach(([x, y], i) => {
        const p = toCanvas(view, x, y);
        if (i === 0) ctx.moveTo(p.x, p.y); else ctx.lineTo(p.x, p.y);
      });
      ctx.closePath();
      ctx.stroke();
      drawn.map = {
        source: cur.source,
        id: map.map_id,
        width: map.width,
        height: map.height,
        resolution: map.resolution,
        origin: { x: map.origin.x, y: map.origin.y, theta: map.origin.theta },
      };
    } else {
      drawn.map = null;
    }
    $("map-note").hidden = !!map;

    drawPaths(view, dpr);
    drawSensors(view, dpr);
    drawRobots(view, dpr);
    if (map) drawScale(view, dpr, H);
    updateMapInfo();
  }

  function drawPaths(view, dpr) {
    let points = 0;
    ctx.strokeStyle = COLORS.path;
    ctx.lineWidth = 2 * dpr;
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    for (const t of state.trajectories.values()) {
      ctx.beginPath();
      let started = false;
      for (const tp of t.poses) {
        const { x, y } = tp.pose;
        if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
        const p = toCanvas(view, x, y);
        if (!started) ctx.moveTo(p.x, p.y); else ctx.lineTo(p.x, p.y);
        started = true;
        points++;
      }
      ctx.stroke();
    }
    drawn.pathPoints = points;
  }

  function drawRobots(view, dpr) {
    drawn.robots = [];
    for (const m of state.robots.values()) {
      const { x, y, theta } = m.pose.pose;
      const p = toCanvas(view, x, y);
      const r = Math.max(7 * dpr, 0.2 * view.s);
      ctx.save();
      ctx.translate(p.x, p.y);
      ctx.rotate(-theta);  // canvas y points down
      ctx.beginPath();
      ctx.arc(0, 0, r, 0, 2 * Math.PI);
      ctx.fillStyle = COLORS.robot;
      ctx.fill();
      ctx.lineWidth = 2 * dpr;
      ctx.strokeStyle = "#ffffff";
      ctx.stroke();
      // heading: a white wedge
      ctx.beginPath();
      ctx.moveTo(r * 0.95, 0);
      ctx.lineTo(-r * 0.35, r * 0.55);
      ctx.lineTo(-r * 0.1, 0);
      ctx.lineTo(-r * 0.35, -r * 0.55);
      ctx.closePath();
      ctx.fillStyle = "#ffffff";
      ctx.fill();
      ctx.restore();
      label(m.robot_id, p.x + r + 4 * dpr, p.y - r - 2 * dpr, COLORS.robot, dpr);
      drawn.robots.push({ id: m.robot_id, x, y, theta });
    }
  }

  // Whether an estimate's pose means anything: an unregistered sensor's never does, and a
  // searching one that was never placed carries a zero pose with a zero covariance.
  function hasPose(e) {
    const p = e.pose.pose;
    if (![p.x, p.y, p.theta].every(Number.isFinite)) return false;
    if (e.state === "unregistered") return false;
    if (e.state === "searching") {
      const cv = e.pose.covariance;
      return cv[0] > 0 || cv[4] > 0 || p.x !== 0 || p.y !== 0 || p.theta !== 0;
    }
    return true;
  }

  // The 2σ ellipse of a 2x2 covariance [a b; b d]: semi-axes and the major axis's angle.
  function ellipse2Sigma(cv) {
    const a = cv[0], b = (cv[1] + cv[3]) / 2, d = cv[4];
    if (![a, b, d].every(Number.isFinite)) return null;
    const mean = (a + d) / 2;
    const root = Math.sqrt(((a - d) / 2) ** 2 + b * b);
    const l1 = Math.max(0, mean + root), l2 = Math.max(0, mean - root);
    return { rx: 2 * Math.sqrt(l1), ry: 2 * Math.sqrt(l2), angle: 0.5 * Math.atan2(2 * b, a - d) };
  }

  function drawSensors(view, dpr) {
    drawn.sensors = {};
    const ids = [...state.sensors.keys()].sort();
    for (const id of ids) {
      const e = state.sensors.get(id);
      drawn.sensors[id] = e.state;
      if (!hasPose(e)) continue;
      const color = COLORS.state[e.state] || COLORS.state.unregistered;
      const { x, y, theta } = e.pose.pose;
      const p = toCanvas(view, x, y);

      const el = ellipse2Sigma(e.pose.covariance);
      if (el && (el.rx > 0 || el.ry > 0)) {
        ctx.beginPath();
        ctx.ellipse(p.x, p.y, Math.max(el.rx * view.s, 0.5), Math.max(el.ry * view.s, 0.5),
          -el.angle, 0, 2 * Math.PI);
        ctx.fillStyle = withAlpha(color, 0.18);
        ctx.fill();
        ctx.lineWidth = 1.5 * dpr;
        ctx.strokeStyle = color;
        ctx.stroke();
      }

      // The arrow: from the sensor along its heading, 0.5 m (24 px at least).
      const len = Math.max(24 * dpr, 0.5 * view.s);
      ctx.save();
      ctx.translate(p.x, p.y);
      ctx.rotate(-theta);
      ctx.lineCap = "round";
      ctx.lineJoin = "round";
      for (const [w, col] of [[5 * dpr, "#ffffff"], [2.5 * dpr, color]]) {
        ctx.beginPath();
        ctx.moveTo(0, 0);
        ctx.lineTo(len, 0);
        ctx.moveTo(len - 8 * dpr, -5 * dpr);
        ctx.lineTo(len, 0);
        ctx.lineTo(len - 8 * dpr, 5 * dpr);
        ctx.lineWidth = w;
        ctx.strokeStyle = col;
        ctx.stroke();
      }
      ctx.beginPath();
      ctx.arc(0, 0, 4.5 * dpr, 0, 2 * Math.PI);
      ctx.fillStyle = color;
      ctx.fill();
      ctx.lineWidth = 1.5 * dpr;
      ctx.strokeStyle = "#ffffff";
      ctx.stroke();
      ctx.restore();

      // The label on the side away from the arrow.
      const lx = p.x - Math.cos(theta) * 14 * dpr;
      const ly = p.y + Math.sin(theta) * 14 * dpr;
      label(id, lx, ly, color, dpr, Math.cos(theta) > 0 ? "right" : "left");
    }
  }

  // A scale bar in the lower left: a round length of 60..150 px.
  function drawScale(view, dpr, H) {
    const want = 100 * dpr / view.s;  // metres in about 100 px
    const p10 = Math.pow(10, Math.floor(Math.log10(want)));
    const len = [1, 2, 5, 10].map((k) => k * p10).find((v) => v * view.s >= 60 * dpr) || 10 * p10;
    const px = len * view.s;
    const x = 14 * dpr, y = H - 14 * dpr;
    ctx.save();
    ctx.fillStyle = "rgba(255, 255, 255, 0.85)";
    ctx.fillRect(x - 6 * dpr, y - 22 * dpr, px + 12 * dpr, 28 * dpr);
    ctx.strokeStyle = "#1d2329";
    ctx.lineWidth = 2 * dpr;
    ctx.beginPath();
    ctx.moveTo(x, y - 6 * dpr);
    ctx.lineTo(x, y);
    ctx.lineTo(x + px, y);
    ctx.lineTo(x + px, y - 6 * dpr);
    ctx.stroke();
    ctx.fillStyle = "#1d2329";
    ctx.font = `${Math.round(11 * dpr)}px system-ui, "DejaVu Sans", sans-serif`;
    ctx.textAlign = "center";
    ctx.textBaseline = "alphabetic";
    ctx.fillText(len >= 1 ? `${len} m` : `${Math.round(len * 100)} cm`, x + px / 2, y - 8 * dpr);
    ctx.restore();
  }

  function label(text, x, y, color, dpr, align) {
    ctx.save();
    ctx.font = `600 ${Math.round(12 * dpr)}px system-ui, "DejaVu Sans", sans-serif`;
    ctx.textAlign = align || "left";
    ctx.textBaseline = "middle";
    ctx.lineWidth = 3.5 * dpr;
    ctx.strokeStyle = "rgba(255, 255, 255, 0.92)";
    ctx.lineJoin = "round";
    ctx.strokeText(text, x, y);
    ctx.fillStyle = color;
    ctx.fillText(text, x, y);
    ctx.restore();
  }

  function withAlpha(hex, a) {
    const n = parseInt(hex.slice(1), 16);
    return `rgba(${(n >> 16) & 255}, ${(n >> 8) & 255}, ${n & 255}, ${a})`;
  }

  // ---------------------------------------------------------------------------------------
  // Header, map info, sensor and node tables.

  function updateHeader() {
    const conn = $("conn");
    conn.className = `conn conn-${state.connection}`;
    let text = state.connection;
    if (state.connection === "disconnected") {
      const s = Math.max(0, Math.ceil((state.retryAt - performance.now()) / 1000));
      text = `disconnected — retrying in ${s} s`;
    }
    $("conn-text").textContent = text;
    $("conn-url").textContent = state.url + (state.serverName ? ` (${state.serverName})` : "");
    const line = $("statusline");
    line.textContent = "";
    const add = (t, cls) => {
      const span = document.createElement("span");
      span.textContent = t;
      if (cls) span.className = cls;
      line.appendChild(span);
    };
    add(`${state.frames} frames`);
    add(" · ");
    add(`${state.decodeErrors} decode errors`, state.decodeErrors ? "bad" : "");
    if (state.lastDecodeError) add(` (last: ${state.lastDecodeError})`, "bad");
    if (state.serverStatus) add(` · server: ${state.serverStatus}`);
    line.title = line.textContent;
  }

  function updateMapInfo() {
    const m = drawn.map;
    $("map-info").textContent = m
      ? `${m.source === "global" ? "global map" : "robot map (no global map yet)"} “${m.id}”: ` +
        `${m.width}×${m.height} cells of ${fmt(m.resolution, 3)} m, origin ` +
        `(${fmt(m.origin.x, 2)}, ${fmt(m.origin.y, 2)})`
      : "no map yet";
  }

  function fmt(v, digits) {
    return Number.isFinite(v) ? v.toFixed(digits) : String(v);
  }

  function updateSensorTable() {
    const body = $("sensors").tBodies[0];
    body.textContent = "";
    const ids = [...state.sensors.keys()].sort();
    for (const id of ids) {
      const e = state.sensors.get(id);
      const tr = document.createElement("tr");
      tr.className = "main-row";
      tr.dataset.sensor = id;
      tr.dataset.state = e.state;
      cell(tr, id, "id");
      const st = cell(tr, "", "");
      const badge = document.createElement("span");
      badge.className = `badge state st-${e.state}`;
      badge.textContent = e.state;
      st.appendChild(badge);
      cell(tr, Number.isFinite(e.fit_score) ? `${Math.round(e.fit_score * 100)}%` : "–", "num");
      body.appendChild(tr);
      const p = e.pose.pose;
      const r = document.createElement("tr");
      r.className = "reason-row";
      const td = cell(r, "", "reason");
      td.colSpan = 3;
      const pose = document.createElement("span");
      pose.className = "pose";
      pose.textContent = hasPose(e)
        ? `(${fmt(p.x, 2)}, ${fmt(p.y, 2)}) m, ${fmt((p.theta * 180) / Math.PI, 0)}°`
        : "no pose yet";
      td.appendChild(pose);
      if (e.reason) td.appendChild(document.createTextNode(` · ${e.reason}`));
      body.appendChild(r);
    }
    $("sensors-empty").hidden = ids.length > 0;
  }

  function cell(tr, text, cls) {
    const td = document.createElement("td");
    td.textContent = text;
    if (cls) td.className = cls;
    tr.appendChild(td);
    return td;
  }

  const NODE_COLUMNS = ["id", "role", "vendor", "version", "uptime", "health", "seen", "counters", "err"];

  function makeNodeRow(id) {
    const tr = document.createElement("tr");
    tr.dataset.node = id;
    for (const c of NODE_COLUMNS) {
      const td = document.createElement("td");
      td.className = c === "uptime" ? "num uptime" : c === "version" || c === "vendor" ? `mono ${c}` : c;
      tr.appendChild(td);
    }
    tr.cells[0].textContent = id;
    return tr;
  }

  function placeNodeRows() {
    const body = $("nodes").tBodies[0];
    const ids = [...state.nodes.keys()].sort();
    for (const id of ids) body.appendChild(state.nodes.get(id).row);  // moves it into order
    $("nodes-empty").hidden = ids.length > 0;
  }

  function fillNodeRow(n) {
    const m = n.msg;
    const c = n.row.cells;
    c[1].textContent = m.role;
    c[2].textContent = m.vendor;
    c[3].textContent = m.version;
    c[4].textContent = uptime(m.uptime_s);
    c[5].textContent = "";
    const h = document.createElement("span");
    h.className = `badge health h-${m.health}`;
    h.textContent = m.health;
    c[5].appendChild(h);
    // Counters, compact: the non-zero ones, then the zero ones folded into one (named on hover).
    c[7].textContent = "";
    const zeros = [];
    for (const k of m.counters) {
      if (k.value === 0n) {
        zeros.push(k.name);
        continue;
      }
      const s = document.createElement("span");
      s.className = "ctr";
      const name = document.createElement("span");
      name.className = "k";
      name.textContent = k.name;
      s.appendChild(name);
      s.appendChild(document.createTextNode(` ${k.value.toString()}`));
      c[7].appendChild(s);
    }
    if (zeros.length) {
      const z = document.createElement("span");
      z.className = "ctr zero";
      z.textContent = `+${zeros.length} at 0`;
      z.title = zeros.join(", ");
      c[7].appendChild(z);
    }
    c[8].textContent = m.last_error;
    c[8].title = m.last_error;
  }

  function uptime(s) {
    if (!Number.isFinite(s) || s < 0) return String(s);
    if (s < 60) return `${s.toFixed(1)} s`;
    const t = Math.floor(s);
    const d = Math.floor(t / 86400), h = Math.floor((t % 86400) / 3600);
    const m = Math.floor((t % 3600) / 60), sec = t % 60;
    const pad = (v) => String(v).padStart(2, "0");
    if (d > 0) return `${d}d ${pad(h)}h ${pad(m)}m`;
    if (h > 0) return `${h}h ${pad(m)}m ${pad(sec)}s`;
    return `${m}m ${pad(sec)}s`;
  }

  function refreshStaleness() {
    const now = performance.now();
    for (const n of state.nodes.values()) {
      const age = now - n.at;
      const stale = age > STALE_MS;
      n.row.classList.toggle("stale", stale);
      n.row.dataset.stale = stale ? "1" : "0";
      const seen = n.row.cells[6];
      seen.textContent = `${(age / 1000).toFixed(1)} s ago`;
      if (stale) {
        const b = document.createElement("span");
        b.className = "badge stale";
        b.textContent = "stale";
        seen.appendChild(b);
      }
    }
  }

  // ---------------------------------------------------------------------------------------

  setInterval(() => {
    refreshStaleness();
    updateHeader();
  }, TICK_MS);

  if (typeof ResizeObserver === "function") {
    new ResizeObserver(() => invalidate()).observe(canvas);
  } else {
    window.addEventListener("resize", invalidate);
  }

  // Test hooks: what the page holds and what its last frame drew.
  window.sensornet = {
    get connected() { return state.connection === "connected"; },
    get connection() { return state.connection; },
    get url() { return state.url; },
    get frames() { return state.frames; },
    get decodeErrors() { return state.decodeErrors; },
    get lastDecodeError() { return state.lastDecodeError; },
    // The map the last frame drew (the global map, else the robot's), or null.
    get map() { return drawn.map ? JSON.parse(JSON.stringify(drawn.map)) : null; },
    // World metres -> canvas backing-store pixels, as the last frame drew.
    worldToCanvas(x, y) {
      const v = drawn.view || fitView(null, canvas.width, canvas.height);
      return toCanvas(v, x, y);
    },
    // Node ids in the health table, in its order, and which of them are stale.
    get nodes() { return [...state.nodes.keys()].sort(); },
    get staleNodes() {
      const now = performance.now();
      return [...state.nodes].filter(([, n]) => now - n.at > STALE_MS).map(([id]) => id).sort();
    },
    // sensor id -> registration state, of every estimate received.
    get sensors() {
      const out = {};
      for (const [id, e] of state.sensors) out[id] = e.state;
      return out;
    },
    // The robots the last frame drew: [{id, x, y, theta}].
    get robots() { return drawn.robots.map((r) => ({ ...r })); },
    get robot() { return drawn.robots.length ? { ...drawn.robots[0] } : null; },
    get pathPoints() { return drawn.pathPoints; },
    get renders() { return drawn.renders; },
  };

  updateHeader();
  invalidate();
  connect();
})();
