// The host <-> firmware link as the host sees it: frame encoding, a streaming frame parser that
// resynchronises after garbage, and decoders of the firmware's messages, all written from the
// documented format (mbot_firmware/protocol/include/mbot_protocol/frame.h, messages.h):
//   0xFF 0xFE len_lo len_hi cksum(len) topic_lo topic_hi payload[len] cksum(topic + payload)
//   cksum(bytes) = 255 - (sum mod 256); payload fields packed, little-endian.

export const TOPIC = Object.freeze({
  TIMESYNC: 201, ODOMETRY: 210, RESET_ODOMETRY: 211, VELOCITY_CMD: 214, IMU: 220, ENCODERS: 221,
  WHEEL_DUTY_CMD: 230, WHEEL_SPEED_CMD: 231, CALIB_REQUEST: 300, CALIB_DATA: 301,
  CALIB_WRITE: 302, CALIB_RUN: 303, STATUS: 310, BOOT_BANNER: 311,
});

export function checksum(bytes) {
  let sum = 0;
  for (const b of bytes) sum = (sum + b) & 0xff;
  return 255 - sum;
}

export function encodeFrame(topic, payload) {
  const len = payload.length;
  const header = [0xff, 0xfe, len & 0xff, len >> 8];
  const body = [topic & 0xff, topic >> 8, ...payload];
  return Uint8Array.from([...header, checksum(header.slice(2)), ...body, checksum(body)]);
}

/** Streaming parser: push(bytes) returns the frames completed; bad candidates drop one byte. */
export class FrameParser {
  constructor() {
    this.buf = [];
    this.skipped = 0;
  }

  push(bytes) {
    this.buf.push(...bytes);
    const frames = [];
    for (;;) {
      const r = this.#tryFrame();
      if (r === null) break;
      if (r === false) {
        this.buf.shift();
        this.skipped++;
        continue;
      }
      frames.push(r);
    }
    return frames;
  }

  // A frame at the buffer start, false if the start cannot begin one, null if more bytes needed.
  #tryFrame() {
    const b = this.buf;
    if (b.length < 1) return null;
    if (b[0] !== 0xff) return false;
    if (b.length < 2) return null;
    if (b[1] !== 0xfe) return false;
    if (b.length < 5) return null;
    if (b[4] !== checksum([b[2], b[3]])) return false;
    const len = b[2] | (b[3] << 8);
    if (len > 512) return false;
    const total = 8 + len;
    if (b.length < total) return null;
    const body = b.slice(5, 7 + len);
    if (b[total - 1] !== checksum(body)) return false;
    this.buf = b.slice(total);
    return { topic: body[0] | (body[1] << 8), payload: Uint8Array.from(body.slice(2)) };
  }
}

class Reader {
  constructor(payload) {
    this.v = new DataView(payload.buffer, payload.byteOffset, payload.byteLength);
    this.o = 0;
  }
  u8() { return this.v.getUint8(this.o++); }
  u16() { const x = this.v.getUint16(this.o, true); this.o += 2; return x; }
  u32() { const x = this.v.getUint32(this.o, true); this.o += 4; return x; }
  i32() { const x = this.v.getInt32(this.o, true); this.o += 4; return x; }
  i64() { const x = this.v.getBigInt64(this.o, true); this.o += 8; return x; }
  u64() { const x = this.v.getBigUint64(this.o, true); this.o += 8; return x; }
  f32() { const x = this.v.getFloat32(this.o, true); this.o += 4; return x; }
  end(name) {
    if (this.o !== this.v.byteLength) throw new Error(`${name}: ${this.v.byteLength} bytes, read ${this.o}`);
  }
}

export function decodeBanner(p) {
  const r = new Reader(p);
  const m = { protocolVersion: r.u8(), major: r.u8(), minor: r.u8(), patch: r.u8() };
  const text = p.slice(4, 36);
  const nul = text.indexOf(0);
  if (nul < 0) throw new Error('banner: text not NUL-terminated');
  m.text = String.fromCharCode(...text.slice(0, nul));
  r.o = 36;
  r.end('banner');
  return m;
}

const fits = (r) => ({
  forward: { slope: r.f32(), interceptMps: r.f32() },
  backward: { slope: r.f32(), interceptMps: r.f32() },
});

export const CALIB_SOURCE = Object.freeze({ 0: 'defaults', 1: 'stored' });
export const CALIB_WRITE = Object.freeze({ 0: 'none', 1: 'accepted', 2: 'rejected', 3: 'storage_failed' });

export function decodeCalibData(p) {
  const r = new Reader(p);
  const m = { requestId: r.u16(), source: CALIB_SOURCE[r.u8()], writeResult: CALIB_WRITE[r.u8()] };
  m.left = fits(r);
  m.right = fits(r);
  m.validMask = r.u8();
  r.end('calib_data');
  return m;
}

// status.imu_kind and imu_load (protocol README, mbot_app/bhi160b.h's mbot_bhi160b_result_t).
const IMU_KIND = ['none', 'ICM-20948', 'BHI160B'];
const IMU_LOAD = ['in use', 'not found', 'no patch in this build', 'patch invalid',
                  'patch built for another ROM', 'upload CRC mismatch', 'patch did not start',
                  'sensor configuration not acknowledged', 'I2C error'];

export function decodeStatus(p) {
  const r = new Reader(p);
  const m = {
    utimeUs: r.i64(), uptimeUs: r.u64(), loopPeriodUs: r.u32(), loopPeriodMaxUs: r.u32(),
    execTimeMaxUs: r.u32(), execTimeMaxCycles: r.u32(), loopOverruns: r.u32(),
    rx: {
      skippedBytes: r.u32(), badLengthChecksum: r.u32(), oversize: r.u32(),
      badPayloadChecksum: r.u32(), unknownTopic: r.u32(), decodeFailures: r.u32(),
    },
    commandTimeouts: r.u32(), imuErrors: r.u32(),
    fwVersion: [r.u8(), r.u8(), r.u8()], protocolVersion: r.u8(),
    calibSource: CALIB_SOURCE[r.u8()], calibValid: r.u8() === 1, timeSynced: r.u8() === 1,
    imuKind: IMU_KIND[r.u8()], imuLoad: IMU_LOAD[r.u8()],
  };
  r.end('status');
  return m;
}

export function decodeImu(p) {
  const r = new Reader(p);
  const v3 = () => [r.f32(), r.f32(), r.f32()];
  const m = { utimeUs: r.i64(), gyroRadps: v3(), accelMps2: v3(), magUt: v3(), tbAnglesRad: v3(), tempC: r.f32() };
  r.end('imu');
  return m;
}

export function decodeOdometry(p) {
  const r = new Reader(p);
  const m = { utimeUs: r.i64(), x: r.f32(), y: r.f32(), theta: r.f32() };
  r.end('odometry');
  return m;
}

export function decodeEncoders(p) {
  const r = new Reader(p);
  const m = {
    utimeUs: r.i64(), leftTicks: r.i64(), rightTicks: r.i64(), leftDelta: r.i32(),
    rightDelta: r.i32(), deltaTimeUs: r.u32(),
  };
  r.end('encoders');
  return m;
}
