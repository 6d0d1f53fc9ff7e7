// sensornet's wire types, decoded by hand from their XCDR1 bytes (the payloads of the raw
// `sensornet/...` channels of sensornet-bridge): a 4-byte encapsulation header (00 01 CDR
// little-endian, 00 00 big-endian), then the fields in IDL order, each primitive aligned to
// its own size counted from the byte after the header; every struct is @final (no DHEADER).
// The layouts are those of idl/*.idl and common/messages/src/cdr.cpp. Every read is bounds
// checked: a short or garbled payload throws a CdrError, never reads past its end.
// A plain script: defines window.SensornetCdr (and module.exports under Node, for tests).
"use strict";

(function (root) {
  const HEADER_BYTES = 4;

  class CdrError extends Error {
    constructor(message) {
      super(message);
      this.name = "CdrError";
    }
  }

  const utf8 = new TextDecoder("utf-8");

  class CdrReader {
    // bytes: a Uint8Array holding the whole payload, encapsulation header included.
    constructor(bytes, type) {
      if (!(bytes instanceof Uint8Array)) throw new CdrError("payload is not a byte array");
      this.type = type || "message";
      this.bytes = bytes;
      this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
      this.pos = 0;
      this.path = [];
      if (bytes.length < HEADER_BYTES) {
        this.fail(`payload of ${bytes.length} bytes has no encapsulation header`);
      }
      if (bytes[0] !== 0x00 || (bytes[1] !== 0x00 && bytes[1] !== 0x01)) {
        this.fail(`encapsulation ${hex(bytes[0])} ${hex(bytes[1])} is not XCDR1 (00 00 or 00 01)`);
      }
      this.le = bytes[1] === 0x01;
      this.pos = HEADER_BYTES;
    }

    fail(what) {
      const where = this.path.length ? `${this.type}.${this.path.join(".")}` : this.type;
      throw new CdrError(`${where} at byte ${this.pos}: ${what}`);
    }

    // Reads one field with its name on the error path.
    field(name, read) {
      this.path.push(name);
      const v = read();
      this.path.pop();
      return v;
    }

    get left() {
      return this.bytes.length - this.pos;
    }

    align(n) {
      const rel = this.pos - HEADER_BYTES;
      this.pos += (n - (rel % n)) % n;
    }

    need(n, what) {
      if (this.pos > this.bytes.length || n > this.bytes.length - this.pos) {
        this.fail(`${what} runs past the end of the ${this.bytes.length}-byte payload`);
      }
    }

    prim(size, get) {
      this.align(size);
      this.need(size, `${size}-byte value`);
      const v = get(this.pos);
      this.pos += size;
      return v;
    }

    u8() { return this.prim(1, (p) => this.view.getUint8(p)); }
    i8() { return this.prim(1, (p) => this.view.getInt8(p)); }
    u16() { return this.prim(2, (p) => this.view.getUint16(p, this.le)); }
    i32() { return this.prim(4, (p) => this.view.getInt32(p, this.le)); }
    u32() { return this.prim(4, (p) => this.view.getUint32(p, this.le)); }
    u64() { return this.prim(8, (p) => this.view.getBigUint64(p, this.le)); }
    f32() { return this.prim(4, (p) => this.view.getFloat32(p, this.le)); }
    f64() { return this.prim(8, (p) => this.view.getFloat64(p, this.le)); }

    bool() {
      const b = this.u8();
      if (b > 1) this.fail(`boolean byte ${b} is neither 0 nor 1`);
      return b === 1;
    }

    // An IDL enum (int32) with `names` as its enumerators, in order.
    enumName(names) {
      const v = this.i32();
      if (v < 0 || v >= names.length) this.fail(`enum value ${v} has no enumerator`);
      return names[v];
    }

    string() {
      const n = this.u32();
      if (n === 0) return "";  // not strictly CDR, but harmless (as common/messages reads it)
      this.need(n, `string of ${n} bytes`);
      if (this.bytes[this.pos + n - 1] !== 0) this.fail("string not NUL-terminated");
      const s = utf8.decode(this.bytes.subarray(this.pos, this.pos + n - 1));
      this.pos += n;
      return s;
    }

    // A sequence's length, checked against what is left: each element takes a byte at least.
    seqLength(minElementBytes) {
      const n = this.u32();
      if (n * (minElementBytes || 1) > this.left) {
        this.fail(`sequence of ${n} elements but ${this.left} bytes left`);
      }
      return n;
    }

    // sequence<int8> as an Int8Array view on the payload (no copy).
    int8Seq() {
      const n = this.seqLength(1);
      const out = new Int8Array(this.bytes.buffer, this.bytes.byteOffset + this.pos, n);
      this.pos += n;
      return out;
    }

    f64Array(count) {
      const out = new Array(count);
      for (let i = 0; i < count; ++i) out[i] = this.f64();
      return out;
    }

    // Cyclone pads a payload to a multiple of 4; anything more is not this type.
    finish() {
      if (this.left > 3) this.fail(`${this.left} bytes left over after the last field`);
    }
  }

  function hex(b) {
    return (b >>> 0).toString(16).padStart(2, "0");
  }

  // ---------------------------------------------------------------------------------------
  // The structs of idl/Common.idl.

  function time(r) {
    const sec = r.field("sec", () => r.i32());
    const nanosec = r.field("nanosec", () => r.u32());
    return { sec, nanosec };
  }

  function header(r) {
    const stamp = r.field("stamp", () => time(r));
    const frame_id = r.field("frame_id", () => r.string());
    return { stamp, frame_id };
  }

  function pose2d(r) {
    const x = r.field("x", () => r.f64());
    const y = r.field("y", () => r.f64());
    const theta = r.field("theta", () => r.f64());
    return { x, y, theta };
  }

  function poseWithCovariance(r) {
    const pose = r.field("pose", () => pose2d(r));
    const covariance = r.field("covariance", () => r.f64Array(9));
    return { pose, covariance };
  }

  // ---------------------------------------------------------------------------------------
  // The top-level types the page reads.

  const HEALTH = ["ok", "warn", "error"];  // HealthLevel
  const REGISTRATION = ["unregistered", "searching", "locked", "displaced"];  // RegistrationState

  // The largest grid the page accepts (cells): anything bigger is damage, not a building.
  const MAX_CELLS = 64 * 1024 * 1024;

  function decodeWith(type, bytes, body) {
    const r = new CdrReader(bytes, type);
    const m = body(r);
    r.finish();
    return m;
  }

  function decodeOccupancyGrid(bytes) {
    return decodeWith("OccupancyGrid", bytes, (r) => {
      const m = {
        header: r.field("header", () => header(r)),
        map_id: r.field("map_id", () => r.string()),
        resolution: r.field("resolution", () => r.f64()),
        width: r.field("width", () => r.u32()),
        height: r.field("height", () => r.u32()),
        origin: r.field("origin", () => pose2d(r)),
        data: r.field("data", () => r.int8Seq()),
      };
      if (!(Number.isFinite(m.resolution) && m.resolution > 0)) {
        r.fail(`resolution ${m.resolution} is not a positive number`);
      }
      if (m.width * m.height > MAX_CELLS) r.fail(`${m.width}x${m.height} cells is too many`);
      if (m.data.length !== m.width * m.height) {
        r.fail(`${m.data.length} cells for a ${m.width}x${m.height} grid`);
      }
      if (![m.origin.x, m.origin.y, m.origin.theta].every(Number.isFinite)) {
        r.fail("origin is not finite");
      }
      return m;
    });
  }

  function decodeRobotPose(bytes) {
    return decodeWith("RobotPose", bytes, (r) => ({
      header: r.field("header", () => header(r)),
      robot_id: r.field("robot_id", () => r.string()),
      pose: r.field("pose", () => poseWithCovariance(r)),
    }));
  }

  function decodeTrajectory(bytes) {
    return decodeWith("Trajectory", bytes, (r) => {
      const h = r.field("header", () => header(r));
      const robot_id = r.field("robot_id", () => r.string());
      const poses = r.field("poses", () => {
        const n = r.seqLength(32);  // a TimedPose2D is 32 bytes at least
        const out = new Array(n);
        for (let i = 0; i < n; ++i) {
          out[i] = r.field(`[${i}]`, () => ({ stamp: time(r), pose: pose2d(r) }));
        }
        return out;
      });
      return { header: h, robot_id, poses };
    });
  }

  function decodeSensorPoseEstimate(bytes) {
    return decodeWith("SensorPoseEstimate", bytes, (r) => ({
      header: r.field("header", () => header(r)),
      sensor_id: r.field("sensor_id", () => r.string()),
      pose: r.field("pose", () => poseWithCovariance(r)),
      fit_score: r.field("fit_score", () => r.f64()),
      overlap: r.field("overlap", () => r.f64()),
      state: r.field("state", () => r.enumName(REGISTRATION)),
      reason: r.field("reason", () => r.string()),
    }));
  }

  function decodeNodeStatus(bytes) {
    return decodeWith("NodeStatus", bytes, (r) => ({
      header: r.field("header", () => header(r)),
      node_id: r.field("node_id", () => r.string()),
      role: r.field("role", () => r.string()),
      version: r.field("version", () => r.string()),
      vendor: r.field("vendor", () => r.string()),
      uptime_s: r.field("uptime_s", () => r.f64()),
      health: r.field("health", () => r.enumName(HEALTH)),
      counters: r.field("counters", () => {
        const n = r.seqLength(12);  // a Counter is 12 bytes at least (length, value)
        const out = new Array(n);
        for (let i = 0; i < n; ++i) {
          out[i] = r.field(`[${i}]`, () => ({ name: r.string(), value: r.u64() }));
        }
        return out;
      }),
      last_error: r.field("last_error", () => r.string()),
    }));
  }

  const api = {
    CdrError,
    CdrReader,
    HEALTH,
    REGISTRATION,
    decodeOccupancyGrid,
    decodeRobotPose,
    decodeTrajectory,
    decodeSensorPoseEstimate,
    decodeNodeStatus,
  };
  if (typeof module !== "undefined" && module.exports) module.exports = api;
  root.SensornetCdr = api;
})(typeof window !== "undefined" ? window : globalThis);
