// The PIL bench: the firmware UF2 running in rp2040js on simulated time, wired to a model of the
// MBot control board (IMU and FRAM on I2C0, encoder pins, motor PWM/DIR pins) and to a host:
// over USB (default: the host enumerates the board, opens the console and the data port, and
// the protocol runs on the data function, interface 2) or over UART0 (link: 'uart', the second
// link for boards wired that way; no USB host is attached then).
//
// Boot: the UF2 is parsed block by block into flash; then the bench does what the RP2040 bootrom
// does for a flash boot (datasheet 2.8.1): checks the CRC-32/MPEG-2 of boot2's first 252 bytes
// against its last word, copies the 256 bytes to SRAM 0x20041F00, and starts the core there
// (SP at the top of SRAM). boot2 itself then configures XIP, sets VTOR and enters the firmware.
//
// Time: the bench steps instructions itself and advances the clock by cycles / clk_sys (read
// from the emulated clock tree each step); while the core sleeps in WFI it skips to the next
// scheduled event. Nothing depends on wall time, so runs are deterministic.
import { RP2040 } from 'rp2040js';

import { attachI2c, Bhi160b, Icm20948, Mb85rc04v } from './devices.mjs';
import { FrameParser, encodeFrame } from './frames.mjs';
import { parseUf2 } from './uf2.mjs';
import { USB, UsbHost } from './usb_host.mjs';

export const PINS = Object.freeze({
  UART_TX: 0, UART_RX: 1, LEFT_PWM: 2, RIGHT_PWM: 3, LEFT_ENC_A: 6, LEFT_ENC_B: 7,
  RIGHT_ENC_A: 8, RIGHT_ENC_B: 9, LEFT_DIR: 14, RIGHT_DIR: 15, IMU_INT: 22, LED: 25,
});
const BOOT2_SRAM = 0x20041f00;
const SRAM_END = 0x20042000;
const FLASH_BASE = 0x10000000;
const UART_BYTE_NS = Math.round(1e9 / (921600 / 10)); // 8N1 at 921600 baud

export function crc32Mpeg2(bytes) {
  let crc = 0xffffffff;
  for (const b of bytes) {
    crc ^= b << 24;
    for (let i = 0; i < 8; i++) crc = crc & 0x80000000 ? (crc << 1) ^ 0x04c11db7 : crc << 1;
  }
  return crc >>> 0;
}

export class MbotBench {
  /** options: { fram: Uint8Array(512) initial FRAM contents, imu: false to remove the IMU,
   *  bhi160b: Uint8Array patch image -> a BHI160B at 0x28 accepting that patch instead of the
   *  ICM-20948, link: 'usb' (default) or 'uart', usbOpen: ports the USB host opens after
   *  enumerating (UsbHost.enumerate; default both with DTR), usbEnumerate: false to leave the
   *  host idle } */
  constructor(uf2Bytes, options = {}) {
    this.mcu = new RP2040();
    this.mcu.logger = { debug() {}, info() {}, warn() {}, error: (c, m) => { throw new Error(`${c}: ${m}`); } };
    const intPin = this.mcu.gpio[PINS.IMU_INT];
    intPin.setInputValue(false); // the bench drives every input (pulls give no level)
    if (options.imu === false) {
      this.imu = null;
    } else if (options.bhi160b) {
      this.imu = new Bhi160b(options.bhi160b, {
        onInterrupt: (level) => intPin.setInputValue(level), clock: () => this.timeUs,
      });
    } else {
      this.imu = new Icm20948();
    }
    this.fram = new Mb85rc04v(options.fram);
    const devices = new Map([[0x50, { device: this.fram, page: 0 }], [0x51, { device: this.fram, page: 1 }]]);
    if (this.imu) devices.set(this.imu instanceof Bhi160b ? 0x28 : 0x68, { device: this.imu });
    attachI2c(this.mcu.i2c[0], devices);

    this.link = options.link ?? 'usb';
    this.rxBytes = []; // the firmware's bytes on the host link
    this.parser = new FrameParser();
    this.frames = []; // {timeUs, topic, payload}
    const fromFirmware = (bytes) => {
      for (const b of bytes) this.rxBytes.push(b);
      for (const f of this.parser.push(bytes)) this.frames.push({ timeUs: this.timeUs, ...f });
    };
    this.uartBytes = 0;
    this.mcu.uart[0].onByte = (b) => {
      this.uartBytes++;
      if (this.link === 'uart') fromFirmware([b]);
    };
    this.consoleText = '';
    this.usbHost = new UsbHost(this.mcu);
    if (this.link === 'usb') {
      this.usbHost.onData[USB.DATA] = (bytes) => fromFirmware(bytes);
      this.usbHost.onData[USB.CONSOLE] = (bytes) => { this.consoleText += String.fromCharCode(...bytes); };
      if (options.usbEnumerate !== false) this.usbHost.enumerate(options.usbOpen);
    }
    this.txQueue = [];
    this.txAlarm = this.mcu.clock.createAlarm(() => this.#feedNextByte());

    this.ledEdges = 0;
    this.mcu.gpio[PINS.LED].addListener(() => this.ledEdges++);
    for (const pin of [PINS.LEFT_ENC_A, PINS.LEFT_ENC_B, PINS.RIGHT_ENC_A, PINS.RIGHT_ENC_B]) {
      this.mcu.gpio[pin].setInputValue(false);
    }
    this.#load(uf2Bytes);
  }

  #load(uf2Bytes) {
    this.mcu.reset(); // fills flash with 0xFF: load after it
    for (const { address, data } of parseUf2(uf2Bytes)) {
      this.mcu.flash.set(data, address - FLASH_BASE);
    }
    const boot2 = this.mcu.flash.slice(0, 256);
    const stored = new DataView(boot2.buffer).getUint32(252, true);
    if (crc32Mpeg2(boot2.slice(0, 252)) !== stored) throw new Error('boot2 CRC mismatch: the bootrom would not boot this image');
    this.mcu.sram.set(boot2, BOOT2_SRAM - 0x20000000);
    this.mcu.core.SP = SRAM_END;
    this.mcu.core.PC = BOOT2_SRAM;
  }

  get timeUs() { return this.mcu.clock.nanos / 1000; }

  /** Runs the firmware for seconds of simulated time. */
  run(seconds) {
    const { mcu } = this;
    const { clock, core } = mcu;
    const end = clock.nanos + seconds * 1e9;
    while (clock.nanos < end) {
      if (core.waiting) {
        // WFI: a pending enabled interrupt wakes the core; otherwise skip to the next event.
        if (core.checkForInterrupts()) {
          core.waiting = false;
          continue;
        }
        const toNext = clock.nextAlarm ? clock.nanosToNextAlarm : end - clock.nanos;
        clock.tick(Math.max(0, Math.min(toNext, end - clock.nanos)));
        continue;
      }
      const cycles = core.executeInstruction();
      clock.tick((cycles * 1e9) / mcu.clkSys);
    }
  }

  /** Queues a frame for the firmware: on the USB data function, or on UART RX one byte per
   *  character time. */
  sendFrame(topic, payload) { this.sendBytes(encodeFrame(topic, payload)); }

  sendBytes(bytes) {
    if (this.link === 'usb') {
      this.usbHost.write(USB.DATA, [...bytes]);
      return;
    }
    const idle = this.txQueue.length === 0;
    this.txQueue.push(...bytes);
    if (idle) this.txAlarm.schedule(UART_BYTE_NS);
  }

  #feedNextByte() {
    this.mcu.uart[0].feedByte(this.txQueue.shift());
    if (this.txQueue.length > 0) this.txAlarm.schedule(UART_BYTE_NS);
  }

  framesOf(topic) { return this.frames.filter((f) => f.topic === topic); }

  /** Duties as the wheels see them: positive drives the robot forward. The board's wiring:
   *  left motor forward with DIR high, right motor (mounted mirrored) forward with DIR low. */
  wheelDuty() {
    const d = this.motorDuty();
    return { left: d.left, right: -d.right };
  }

  /** Duty on the pins: PWM compare / (TOP + 1) of slice 1, positive while DIR is high. */
  motorDuty() {
    const ch = this.mcu.pwm.channels[1];
    const period = (ch.top & 0xffff) + 1;
    const dir = (pin) => (this.mcu.gpio[pin].outputValue ? 1 : -1);
    return {
      left: ((ch.cc & 0xffff) / period) * dir(PINS.LEFT_DIR),
      right: (((ch.cc >>> 16) & 0xffff) / period) * dir(PINS.RIGHT_DIR),
    };
  }
}
