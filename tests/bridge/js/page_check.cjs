#!/usr/bin/env node
// Checks sensornet-bridge's web page (tools/bridge/web) in headless Chromium, driven by
// playwright-core: Debian's /usr/bin/chromium, never a browser of Playwright's own.
//   node page_check.cjs --url URL --expect FILE.json [--screenshot OUT.png] [--timeout-s 60]
//                       [--chromium PATH] [--npm-dir DIR] [--viewport WxH]
// playwright-core is found by require (NODE_PATH, as the tests set it to build/npm/node_modules),
// else in DIR/node_modules (--npm-dir), else in the tree's build/npm (deploy/install-npm-deps.sh).
//
// The expect file (world coordinates in metres):
//   {"nodes": ["s0", "robot_node/robot", ...],   every one a row of the node table
//    "sensors": {"s0": "locked", ...},            optional: the state each sensor shows
//    "occupied": [[x, y], ...],                   canvas dark there (a wall)
//    "free": [[x, y], ...],                       canvas light there
//    "robot": true | false,                       optional: the robot drawn, or not
//    "allowDecodeErrors": false}                  optional: else any decode error fails
// It loads the page and waits (polling window.sensornet, up to --timeout-s, a give-up bound)
// until the page is connected, shows a map, every expected node is a row of its table and
// every expected sensor state and the robot are shown; then checks all of it once, reading the
// DOM for the tables and the canvas's pixels (getImageData, a 3x3 neighbourhood of each
// point: occupied passes when its darkest pixel has luminance < 100, free when its median
// luminance is > 200), and writes the screenshot (also on a failure).
// Prints one line per failed check and a closing "N passed, N failed".
// Exit 0: all good; 1: a check failed (or the page never came up); 2: usage;
// 77: skipped (playwright-core cannot be required, or no Chromium at the path).
"use strict";

const fs = require("fs");
const path = require("path");

const SKIP = 77;
const DARK_BELOW = 100;
const LIGHT_ABOVE = 200;
const CHROMIUM_ARGS = [
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--disable-dev-shm-usage",
];

function say(line) {
  process.stdout.write(`page_check: ${line}\n`);
}

function usage(why) {
  if (why) process.stderr.write(`page_check: ${why}\n`);
  process.stderr.write("usage: page_check.cjs --url URL --expect FILE.json [--screenshot OUT.png] " +
    "[--timeout-s 60] [--chromium PATH] [--npm-dir DIR] [--viewport WxH]\n");
  process.exit(2);
}

function parseArgs(argv) {
  const o = { timeoutS: 60, chromium: "/usr/bin/chromium", viewport: { width: 1400, height: 900 } };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) usage(`${a} needs a value`);
      return argv[++i];
    };
    if (a === "--url") o.url = value();
    else if (a === "--expect") o.expect = value();
    else if (a === "--screenshot") o.screenshot = value();
    else if (a === "--timeout-s") o.timeoutS = Number(value());
    else if (a === "--chromium") o.chromium = value();
    else if (a === "--npm-dir") o.npmDir = value();
    else if (a === "--viewport") {
      const m = /^(\d+)x(\d+)$/.exec(value());
      if (!m) usage("--viewport is WIDTHxHEIGHT");
      o.viewport = { width: Number(m[1]), height: Number(m[2]) };
    } else if (a === "-h" || a === "--help") usage();
    else usage(`unknown argument ${JSON.stringify(a)}`);
  }
  if (!o.url || !o.expect) usage("--url and --expect are required");
  if (!(o.timeoutS > 0)) usage("--timeout-s must be a positive number");
  return o;
}

function isPoint(p) {
  return Array.isArray(p) && p.length === 2 && p.every((v) => typeof v === "number" && Number.isFinite(v));
}

function loadExpect(file) {
  let e;
  try {
    e = JSON.parse(fs.readFileSync(file, "utf8"));
  } catch (error) {
    usage(`expect file ${file}: ${error.message}`);
  }
  if (!e || typeof e !== "object" || Array.isArray(e)) usage(`expect file ${file}: not a JSON object`);
  const out = {
    nodes: e.nodes === undefined ? [] : e.nodes,
    sensors: e.sensors === undefined ? {} : e.sensors,
    occupied: e.occupied === undefined ? [] : e.occupied,
    free: e.free === undefined ? [] : e.free,
    robot: e.robot,
    allowDecodeErrors: e.allowDecodeErrors === true,
  };
  if (!Array.isArray(out.nodes) || !out.nodes.every((n) => typeof n === "string")) {
    usage(`expect file ${file}: "nodes" is not an array of strings`);
  }
  if (!out.sensors || typeof out.sensors !== "object" || Array.isArray(out.sensors) ||
      !Object.values(out.sensors).every((s) => typeof s === "string")) {
    usage(`expect file ${file}: "sensors" is not an object of id -> state`);
  }
  for (const k of ["occupied", "free"]) {
    if (!Array.isArray(out[k]) || !out[k].every(isPoint)) {
      usage(`expect file ${file}: "${k}" is not an array of [x, y]`);
    }
  }
  if (out.robot !== undefined && typeof out.robot !== "boolean") {
    usage(`expect file ${file}: "robot" is not true or false`);
  }
  return out;
}

function requirePlaywright(npmDir) {
  const tries = ["playwright-core"];
  if (npmDir) tries.push(path.join(path.resolve(npmDir), "node_modules", "playwright-core"));
  tries.push(path.join(__dirname, "..", "..", "..", "build", "npm", "node_modules", "playwright-core"));
  let first = null;
  for (const t of tries) {
    try {
      return require(t);
    } catch (error) {
      if (!error || error.code !== "MODULE_NOT_FOUND") throw error;
      if (!first) first = String(error.message).split("\n")[0];
    }
  }
  say(`skipped: playwright-core cannot be required (${first}); NODE_PATH=${process.env.NODE_PATH || ""}; ` +
    "install it with deploy/install-npm-deps.sh");
  process.exit(SKIP);
}

// ---------------------------------------------------------------------------------------
// In the page: what the page shows, read from its DOM, its canvas and window.sensornet.
// (Serialised by Playwright: no closures over this file.)

function pageReady(expect) {
  const h = window.sensornet;
  if (!h) return { ready: false, why: "window.sensornet is not there" };
  if (!h.connected) return { ready: false, why: `not connected (${h.connection})` };
  if (!h.map) return { ready: false, why: "no map drawn" };
  const rows = new Set([...document.querySelectorAll("#nodes tbody tr[data-node]")].map((r) => r.dataset.node));
  const missing = expect.nodes.filter((n) => !rows.has(n));
  if (missing.length) return { ready: false, why: `nodes not in the table: ${missing.join(", ")}` };
  for (const [id, st] of Object.entries(expect.sensors)) {
    const tr = document.querySelector(`#sensors tbody tr[data-sensor="${CSS.escape(id)}"]`);
    if (!tr) return { ready: false, why: `sensor ${id} not in the sensor table` };
    if (tr.dataset.state !== st) return { ready: false, why: `sensor ${id} is ${tr.dataset.state}, not ${st}` };
  }
  if (expect.robot === true && !h.robot) return { ready: false, why: "no robot drawn" };
  return { ready: true, why: "" };
}

function pageSnapshot(expect) {
  const h = window.sensornet;
  const out = { hook: !!h, dom: {}, samples: { occupied: [], free: [] }, robotSample: null };
  if (!h) return out;
  out.connected = h.connected;
  out.connection = h.connection;
  out.frames = h.frames;
  out.decodeErrors = h.decodeErrors;
  out.lastDecodeError = h.lastDecodeError;
  out.map = h.map;
  out.nodes = h.nodes;
  out.staleNodes = h.staleNodes || [];
  out.sensors = h.sensors;
  out.robot = h.robot;

  out.dom.nodes = [...document.querySelectorAll("#nodes tbody tr[data-node]")].map((tr) => ({
    id: tr.dataset.node,
    firstCell: tr.cells[0] ? tr.cells[0].textContent.trim() : "",
    stale: tr.classList.contains("stale"),
  }));
  out.dom.sensors = [...document.querySelectorAll("#sensors tbody tr[data-sensor]")].map((tr) => {
    const badge = tr.querySelector(".state");
    return { id: tr.dataset.sensor, state: badge ? badge.textContent.trim() : "" };
  });

  const canvas = document.getElementById("map");
  const ctx = canvas.getContext("2d");
  const lum = (d, k) => 0.2126 * d[k] + 0.7152 * d[k + 1] + 0.0722 * d[k + 2];
  const box = (cx, cy, r) => {
    const x0 = Math.max(0, cx - r), y0 = Math.max(0, cy - r);
    const x1 = Math.min(canvas.width - 1, cx + r), y1 = Math.min(canvas.height - 1, cy + r);
    if (x1 < x0 || y1 < y0) return null;
    return { data: ctx.getImageData(x0, y0, x1 - x0 + 1, y1 - y0 + 1).data };
  };
  for (const kind of ["occupied", "free"]) {
    for (const [x, y] of expect[kind]) {
      const p = h.worldToCanvas(x, y);
      const px = Math.round(p.x), py = Math.round(p.y);
      const s = { world: [x, y], canvas: [px, py], inside: false, lums: [] };
      if (px >= 1 && py >= 1 && px < canvas.width - 1 && py < canvas.height - 1) {
        s.inside = true;
        const b = box(px, py, 1);
        for (let k = 0; k < b.data.length; k += 4) s.lums.push(Math.round(lum(b.data, k)));
      }
      out.samples[kind].push(s);
    }
  }
  if (h.robot) {
    const p = h.worldToCanvas(h.robot.x, h.robot.y);
    const px = Math.round(p.x), py = Math.round(p.y);
    const b = box(px, py, 5);
    let blue = 0;
    if (b) {
      for (let k = 0; k < b.data.length; k += 4) {
        const [r, g, bl] = [b.data[k], b.data[k + 1], b.data[k + 2]];
        if (bl > 120 && bl > r + 60 && bl > g + 20) blue++;
      }
    }
    out.robotSample = { canvas: [px, py], bluePixels: blue };
  }
  out.canvas = { width: canvas.width, height: canvas.height };
  return out;
}

// ---------------------------------------------------------------------------------------

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  const expect = loadExpect(opts.expect);
  const pw = requirePlaywright(opts.npmDir);
  if (!fs.existsSync(opts.chromium)) {
    say(`skipped: no Chromium at ${opts.chromium} (Debian: apt-get install chromium)`);
    process.exit(SKIP);
  }

  // The timeout bounds the wait for the page; launching and the checks get a margin on top.
  const hard = setTimeout(() => {
    say(`FAIL: gave up after ${opts.timeoutS + 60} s in all (Chromium or the page hangs)`);
    process.exit(1);
  }, (opts.timeoutS + 60) * 1000);
  hard.unref();

  let passed = 0;
  const failures = [];
  const check = (ok, what) => {
    if (ok) passed++;
    else {
      failures.push(what);
      say(`FAIL: ${what}`);
    }
  };

  const browser = await pw.chromium.launch({
    executablePath: opts.chromium,
    headless: true,
    args: CHROMIUM_ARGS,
    timeout: 30000,
  });
  const pageErrors = [];
  try {
    const context = await browser.newContext({ viewport: opts.viewport, deviceScaleFactor: 1 });
    const page = await context.newPage();
    page.on("pageerror", (error) => pageErrors.push(String(error && error.message ? error.message : error)));
    page.on("console", (m) => {
      if (m.type() === "error") process.stderr.write(`page_check: page console error: ${m.text()}\n`);
    });

    const deadline = Date.now() + opts.timeoutS * 1000;
    let loaded = false;
    try {
      const res = await page.goto(opts.url, { waitUntil: "load", timeout: opts.timeoutS * 1000 });
      loaded = true;
      check(!res || res.ok(), `loading ${opts.url}: HTTP ${res && res.status()}`);
    } catch (error) {
      check(false, `cannot load ${opts.url}: ${error.message.split("\n")[0]}`);
    }

    let ready = { ready: false, why: "page not loaded" };
    if (loaded) {
      while (Date.now() < deadline) {
        try {
          ready = await page.evaluate(pageReady, expect);
        } catch (error) {
          ready = { ready: false, why: `evaluate: ${error.message.split("\n")[0]}` };
        }
        if (ready.ready) break;
        await page.waitForTimeout(250);
      }
      if (!ready.ready) say(`note: still not ready after ${opts.timeoutS} s (${ready.why}); checking what is there`);
    }

    if (loaded) {
      const snap = await page.evaluate(pageSnapshot, expect);
      if (!snap.hook) {
        check(false, "window.sensornet (the page's test hooks) is not there");
      } else {
        check(snap.connected, `page not connected to the bridge (${snap.connection})`);
        check(snap.map !== null, "no map drawn on the canvas");
        if (snap.map) {
          say(`map: ${snap.map.source} "${snap.map.id}" ${snap.map.width}x${snap.map.height} @ ${snap.map.resolution} m; ` +
            `${snap.frames} frames, ${snap.decodeErrors} decode errors; canvas ${snap.canvas.width}x${snap.canvas.height}`);
        }
        if (!expect.allowDecodeErrors) {
          check(snap.decodeErrors === 0, `${snap.decodeErrors} decode errors (last: ${snap.lastDecodeError})`);
        }

        const domNodes = new Map(snap.dom.nodes.map((n) => [n.id, n]));
        for (const id of expect.nodes) {
          const row = domNodes.get(id);
          check(row && row.firstCell === id,
            row ? `node ${id}: its row's first cell reads ${JSON.stringify(row.firstCell)}` : `node ${id}: no row in the node table`);
          if (row && row.stale) say(`note: node ${id} is shown stale`);
        }

        const domSensors = new Map(snap.dom.sensors.map((s) => [s.id, s]));
        for (const [id, st] of Object.entries(expect.sensors)) {
          const row = domSensors.get(id);
          check(row && row.state === st,
            row ? `sensor ${id}: the table shows ${JSON.stringify(row.state)}, expected ${JSON.stringify(st)}` : `sensor ${id}: no row in the sensor table`);
          check(snap.sensors[id] === st, `sensor ${id}: window.sensornet.sensors says ${JSON.stringify(snap.sensors[id])}, expected ${JSON.stringify(st)}`);
        }

        const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
        for (const s of snap.samples.occupied) {
          const where = `occupied point (${s.world.join(", ")}) at canvas pixel (${s.canvas.join(", ")})`;
          if (!s.inside) check(false, `${where}: outside the canvas`);
          else check(Math.min(...s.lums) < DARK_BELOW, `${where}: not dark (luminance ${s.lums.join(" ")}, darkest must be < ${DARK_BELOW})`);
        }
        for (const s of snap.samples.free) {
          const where = `free point (${s.world.join(", ")}) at canvas pixel (${s.canvas.join(", ")})`;
          if (!s.inside) check(false, `${where}: outside the canvas`);
          else check(median(s.lums) > LIGHT_ABOVE, `${where}: not light (luminance ${s.lums.join(" ")}, median must be > ${LIGHT_ABOVE})`);
        }

        if (expect.robot === true) {
          check(snap.robot !== null, "no robot drawn (window.sensornet.robot is null)");
          if (snap.robotSample) {
            check(snap.robotSample.bluePixels >= 5,
              `robot at canvas pixel (${snap.robotSample.canvas.join(", ")}): ${snap.robotSample.bluePixels} robot-coloured pixels around it (5 at least)`);
          }
        } else if (expect.robot === false) {
          check(snap.robot === null, `a robot is drawn at (${snap.robot && [snap.robot.x, snap.robot.y].join(", ")}), none expected`);
        }
      }
      check(pageErrors.length === 0, `uncaught errors in the page: ${pageErrors.join(" | ")}`);

      if (opts.screenshot) {
        try {
          await page.screenshot({ path: opts.screenshot });
          say(`screenshot: ${opts.screenshot}`);
        } catch (error) {
          check(false, `screenshot ${opts.screenshot}: ${error.message.split("\n")[0]}`);
        }
      }
    }
  } finally {
    await browser.close().catch(() => {});
  }

  say(failures.length ? `FAILED: ${failures.length} check(s)` : "all checks passed");
  process.stdout.write(`page_check: ${passed} passed, ${failures.length} failed\n`);
  process.exit(failures.length ? 1 : 0);
}

main().catch((error) => {
  say(`FAIL: ${error && error.stack ? error.stack : String(error)}`);
  process.exit(1);
});
