// I2C devices of the MBot control board, modelled at register level for rp2040js's I2C master
// hooks. Each device sees start, address, written bytes, read requests and stop.

/** Register-pointer device base: the first byte written after START is the register address,
 *  later writes store and auto-increment, reads return and auto-increment. */
class RegisterDevice {
  constructor() {
    this.pointer = 0;
    this.firstByte = true;
  }
  start() { this.firstByte = true; }
  write(value) {
    if (this.firstByte) {
      this.pointer = value;
      this.firstByte = false;
      return;
    }
    this.store(this.pointer, value);
    this.pointer = (this.pointer + 1) & 0xff;
  }
  read() {
    const v = this.load(this.pointer);
    this.pointer = (this.pointer + 1) & 0xff;
    return v;
  }
}

/** ICM-20948-style IMU: WHO_AM_I 0xEA in bank 0, REG_BANK_SEL at 0x7F, accel/gyro/temp data at
 *  0x2D..0x3A (big-endian int16) at +-4 g and +-500 dps. The data registers show the latest
 *  latched `sample` (set by the plant coupling once per output-data period, as the real chip
 *  updates them at its ODR), quantised to the chip's LSB. */
export class Icm20948 extends RegisterDevice {
  constructor() {
    super();
    this.bank = 0;
    this.banks = [new Uint8Array(256), new Uint8Array(256), new Uint8Array(256), new Uint8Array(256)];
    this.banks[0][0x00] = 0xea;
    this.sample = { gyroRadps: [0, 0, 0], accelMps2: [0, 0, 9.80665], tempC: 25 };
  }
  /** Gyro output data period as the firmware configured it: 1.125 kHz / (1 + GYRO_SMPLRT_DIV)
   *  (bank 2 register 0x00, the DLPF-on rate), rounded to whole microseconds. The accelerometer
   *  is taken to sample with it (the firmware sets both dividers alike). */
  samplePeriodUs() { return Math.round((1e6 * (1 + this.banks[2][0x00])) / 1125); }

  /** New data: { gyroRadps: [x, y, z], accelMps2: [x, y, z] }, temperature 25 C. */
  latch(sample) { this.sample = { ...sample, tempC: 25 }; }

  store(reg, value) {
    if (reg === 0x7f) {
      this.bank = (value >> 4) & 3;
      return;
    }
    this.banks[this.bank][reg] = value;
  }
  load(reg) {
    if (reg === 0x7f) return this.bank << 4;
    if (this.bank === 0 && reg >= 0x2d && reg <= 0x3a) return this.#dataByte(reg - 0x2d);
    return this.banks[this.bank][reg];
  }
  #dataByte(index) {
    const s = this.sample;
    const words = [
      ...s.accelMps2.map((a) => (a / 9.80665) * 8192),
      ...s.gyroRadps.map((g) => (g * 180) / Math.PI * 65.5),
      (s.tempC - 21) * 333.87,
    ];
    const w = Math.max(-32768, Math.min(32767, Math.round(words[index >> 1])));
    const u = w & 0xffff;
    return index & 1 ? u & 0xff : u >> 8;
  }
}

/** MB85RC04V FRAM: 512 bytes; the device address's bit 0 is memory address bit 8, then one byte
 *  of word address; reads and writes auto-increment, wrapping at 512. Starts erased (0xFF) unless
 *  given contents. */
export class Mb85rc04v {
  constructor(contents) {
    this.mem = new Uint8Array(512).fill(0xff);
    if (contents) this.mem.set(contents);
    this.addr = 0;
    this.firstByte = true;
    this.page = 0;
  }
  select(page) { this.page = page; }
  start() { this.firstByte = true; }
  write(value) {
    if (this.firstByte) {
      this.addr = (this.page << 8) | value;
      this.firstByte = false;
      return;
    }
    this.mem[this.addr] = value;
    this.addr = (this.addr + 1) & 0x1ff;
  }
  read() {
    const v = this.mem[this.addr];
    this.addr = (this.addr + 1) & 0x1ff;
    return v;
  }
}

/** Connects devices to an rp2040js RPI2C: addresses map to a device (or to [device, page] for
 *  the FRAM's two addresses); unknown addresses NACK. Transfers complete immediately. */
export function attachI2c(i2c, devices) {
  let current = null;
  i2c.onStart = () => i2c.completeStart();
  i2c.onConnect = (address) => {
    const entry = devices.get(address);
    if (!entry) {
      current = null;
      i2c.completeConnect(false);
      return;
    }
    current = entry.device;
    if (entry.page !== undefined) current.select(entry.page);
    current.start();
    i2c.completeConnect(true);
  };
  i2c.onWriteByte = (value) => {
    current.write(value);
    i2c.completeWrite(true);
  };
  i2c.onReadByte = () => i2c.completeRead(current.read());
  i2c.onStop = () => i2c.completeStop();
}

/** CRC-32 as zlib computes it (reflected 0xEDB88320). The model's upload CRC: the real chip's
 *  algorithm is not public, and the firmware only compares the chip's value with the patch
 *  header's, so made-up test patches carry this one (mbot-bhi160b-patch make-test). */
export function crc32Zlib(bytes) {
  let crc = 0xffffffff;
  for (const b of bytes) {
    crc ^= b;
    for (let i = 0; i < 8; i++) crc = crc & 1 ? (crc >>> 1) ^ 0xedb88320 : crc >>> 1;
  }
  return (crc ^ 0xffffffff) >>> 0;
}

const BHI_FIFO_WINDOW = 50;

/** Bosch BHI160B sensor hub at register level (the host interface of mbot_app/bhi160b_protocol.h,
 *  written from Bosch's BHy1 host driver and the datasheet): product id 0x83, ROM 0x2DAD (DI03).
 *
 *  Patch upload: after reset (0x9B) and host upload (chip control 0x34 bit 1) every byte written
 *  to the upload port 0x96 (which does not auto-increment) is received; 0x97..0x9A read the CRC
 *  of what arrived (words un-reversed, crc32Zlib). A CPU run request (0x34 bit 0) starts the
 *  patch only if what arrived is exactly the payload of the image this model was given (the
 *  test's own made-up patch) and that image's header CRC is right; otherwise the chip stays
 *  halted (`refused`), serves nothing and acknowledges nothing. Once running it puts the meta
 *  event "initialized" in the FIFO.
 *
 *  Sensors: parameter page 3, parameter 0x40 + id written through 0x5C..0x63 with request 0x64
 *  (bit 7), acknowledged on 0x3A with the request value; rate and dynamic range are kept for
 *  the accelerometer (1) and gyroscope (4).
 *
 *  FIFO: the plant coupling calls latch(sample) every samplePeriodUs() (the configured gyro
 *  rate): a timestamp event, an accelerometer and a gyroscope event (int16 at full scale = the
 *  configured range) are appended. The interrupt output (onInterrupt(level), GPIO22) is high
 *  while events wait. Reading "bytes remaining" (0x38) when no transfer is open takes everything
 *  queued as one transfer (the pin drops); byte k of it is read at register k mod 50 (the window
 *  turns after 0x31). Every transfer is logged with its time and gyro events (`transfers`). */
export class Bhi160b extends RegisterDevice {
  /** patchImage: Uint8Array the test built; onInterrupt(level); clock(): emulated time [us] */
  constructor(patchImage, { onInterrupt = () => {}, clock = () => 0 } = {}) {
    super();
    this.image = patchImage;
    this.onInterrupt = onInterrupt;
    this.clock = clock;
    this.regs = new Uint8Array(256);
    this.state = 'rom'; // rom | upload | halted | running
    this.received = [];
    this.resets = 0;
    this.cpuRunRequests = 0;
    this.refused = null; // why a CPU run request was refused
    this.sensors = new Map(); // id -> { rateHz, range }
    this.fifo = [];
    this.transfer = [];
    this.transferRead = 0;
    this.page = 0;
    this.intLevel = false;
    this.transfers = []; // { timeUs, gyro: [{ raw: [x,y,z], radps: [x,y,z] }] }
    this.pendingGyro = [];
    this.timestamp = 0;
    this.latched = 0;
  }

  /** CRC of the upload so far, as the chip's register shows it. */
  uploadCrc() {
    const file = new Uint8Array(this.received.length);
    for (let w = 0; w + 4 <= this.received.length; w += 4) {
      for (let k = 0; k < 4; k++) file[w + k] = this.received[w + 3 - k];
    }
    return crc32Zlib(file);
  }

  headerCrc() { return new DataView(this.image.buffer, this.image.byteOffset).getUint32(4, true); }

  samplePeriodUs() {
    const gyro = this.sensors.get(4);
    return gyro && gyro.rateHz > 0 ? Math.round(1e6 / gyro.rateHz) : 10000;
  }

  /** New plant sample { gyroRadps, accelMps2 }: FIFO events, if the patch runs and the gyro is on. */
  latch(sample) {
    const gyro = this.sensors.get(4);
    const accel = this.sensors.get(1);
    if (this.state !== 'running' || !gyro || gyro.rateHz === 0) return;
    this.latched++;
    this.timestamp = (this.timestamp + 320) & 0xffff; // 1/32 ms ticks per 10 ms
    this.#push([252, this.timestamp & 0xff, this.timestamp >> 8]);
    if (accel && accel.rateHz > 0) {
      this.#push(vectorEvent(1, sample.accelMps2.map((a) => (a / 9.80665 / accel.range) * 32768)));
    }
    const raw = sample.gyroRadps.map((g) => int16((g * 180) / Math.PI / gyro.range * 32768));
    this.#push(vectorEvent(4, raw));
    this.pendingGyro.push({ raw, radps: [...sample.gyroRadps] });
  }

  #push(bytes) {
    this.fifo.push(...bytes);
    this.#updateInterrupt();
  }

  #updateInterrupt() {
    const level = this.fifo.length > 0;
    if (level !== this.intLevel) {
      this.intLevel = level;
      this.onInterrupt(level);
    }
  }

  write(value) {
    if (!this.firstByte && this.pointer === 0x96) { // upload port: no auto-increment
      if (this.state === 'upload') this.received.push(value);
      return;
    }
    super.write(value);
  }

  store(reg, value) {
    this.regs[reg] = value;
    if (reg === 0x9b && (value & 1)) this.#reset();
    if (reg === 0x34) this.#chipControl(value);
    if (reg === 0x64) this.#parameterRequest(value);
  }

  #reset() {
    this.resets++;
    this.state = 'rom';
    this.received = [];
    this.sensors.clear();
    this.fifo = [];
    this.transfer = [];
    this.transferRead = 0;
    this.#updateInterrupt();
  }

  #chipControl(value) {
    if (value & 2) {
      if (this.state !== 'upload') this.received = [];
      this.state = 'upload';
      return;
    }
    if (value & 1) {
      this.cpuRunRequests++;
      const payload = this.image.subarray(16);
      const same = this.received.length === payload.length &&
        this.received.every((b, i) => b === payload[(i & ~3) + 3 - (i & 3)]);
      if (!same) this.refused = 'the upload is not the test patch';
      else if (crc32Zlib(payload) !== this.headerCrc()) this.refused = 'the patch header CRC is wrong';
      else this.refused = null;
      this.state = this.refused ? 'halted' : 'running';
      if (this.state === 'running') this.#push([254, 16, 0, 0]); // meta event: initialized
      return;
    }
    if (this.state === 'upload') this.state = 'halted';
  }

  #parameterRequest(value) {
    if ((value & 0x80) === 0) {
      this.regs[0x3a] = 0;
      return;
    }
    const param = value & 0x7f;
    if (this.state !== 'running' || this.regs[0x54] !== 3 || param < 0x40 || param >= 0x60) return;
    const r = this.regs;
    this.sensors.set(param - 0x40, { rateHz: r[0x5c] | (r[0x5d] << 8), range: r[0x62] | (r[0x63] << 8) });
    this.regs[0x3a] = value;
  }

  load(reg) {
    if (reg < BHI_FIFO_WINDOW) {
      const at = this.page * BHI_FIFO_WINDOW + reg;
      this.transferRead = Math.max(this.transferRead, at + 1);
      if (reg === BHI_FIFO_WINDOW - 1) this.page++;
      return at < this.transfer.length ? this.transfer[at] : 0;
    }
    const left = Math.max(0, this.transfer.length - this.transferRead);
    switch (reg) {
      case 0x38:
        if (left === 0) return this.#openTransfer() & 0xff;
        return left & 0xff;
      case 0x39: return left >> 8;
      case 0x70: return 0xad;
      case 0x71: return 0x2d;
      case 0x90: return 0x83;
      case 0x91: return 0x03;
      case 0x97: case 0x98: case 0x99: case 0x9a:
        return (this.uploadCrc() >>> (8 * (reg - 0x97))) & 0xff;
      default: return this.regs[reg];
    }
  }

  #openTransfer() {
    this.transfer = this.fifo;
    this.fifo = [];
    this.transferRead = 0;
    this.page = 0;
    this.#updateInterrupt();
    if (this.transfer.length > 0) {
      this.transfers.push({ timeUs: this.clock(), gyro: this.pendingGyro });
      this.pendingGyro = [];
    }
    return this.transfer.length;
  }
}

function int16(x) { return Math.max(-32768, Math.min(32767, Math.round(x))); }

function vectorEvent(id, values) {
  const bytes = [id];
  for (const v of values) {
    const u = int16(v) & 0xffff;
    bytes.push(u & 0xff, u >> 8);
  }
  bytes.push(3); // status: high accuracy
  return bytes;
}
