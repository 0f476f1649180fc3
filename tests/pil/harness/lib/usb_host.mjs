// The USB cable and the host at its other end, for the emulated board.
//
// 1. The controller's buffer handling, datasheet-faithful (RP2040 datasheet 4.1.2.5): it
//    replaces rp2040js's device-mode handling of buffer control writes (RPUSBController
//    .DPRAMUpdated), which handles double-buffered endpoints wrongly (buffer 1 alone is ignored,
//    both buffers are sent in the order 1, 0, OUT data always lands in buffer 0) and does not
//    model STALL (pil_quirks checks that this is still so). Here, per endpoint and direction: a
//    buffer selector that starts at buffer 0 (after a bus reset, or the firmware's RESET bit)
//    and alternates on double-buffered endpoints; one packet per transaction, in selector order,
//    only into or out of a buffer whose AVAILABLE bit the firmware set; on completion the
//    controller writes the buffer's control half back (AVAILABLE cleared; OUT: FULL and the
//    length) and raises the endpoint's BUFF_STATUS bit; a STALL bit (with EP_STALL_ARM for EP0)
//    answers the host's next token with STALL. Transactions take bus time ((bytes + 13) x 8
//    bits at 12 Mbit/s) on simulated time, one at a time; the device must have the address the
//    host uses (ADDR_ENDP), or it does not answer.
// 2. The host: Linux's enumeration sequence (two resets, GET_DESCRIPTOR 64 at address 0,
//    SET_ADDRESS, device, configuration and string descriptors, SET_CONFIGURATION), then opening
//    ports the way cdc-acm does (SET_LINE_CODING, SET_CONTROL_LINE_STATE DTR|RTS), reading the
//    bulk IN endpoint of every open port continuously and writing OUT data in 64-byte packets.
//    Steps run one after another as the emulation goes (no wall time); each is recorded in the
//    transcript with its result ('ok', 'stall' or 'timeout': a device that does not answer within
//    50 ms). Suspend, resume, unplug and replug are host actions too.
export const USB = Object.freeze({ CONSOLE: 0, DATA: 1 });

const EP0_BUF = 0x100;
const BUF_FULL = 1 << 15;
const BUF_AVAILABLE = 1 << 10;
const BUF_STALL = 1 << 11;
const BUF_RESET = 1 << 12;
const LEN_MASK = 0x3ff;
const SIE_BUS_RESET = 1 << 19;
const SIE_SUSPENDED = 1 << 4;
const SIE_RESUME = 1 << 11;
const TIMEOUT_NS = 50e6;
const bulkEp = (f) => 2 * f + 2;

const packetNs = (bytes) => Math.round(((bytes + 13) * 8 * 1e9) / 12e6);
export const setupPacket = (type, request, value, index, length) =>
  Uint8Array.from([type, request, value & 0xff, value >> 8, index & 0xff, index >> 8, length & 0xff, length >> 8]);

export class UsbHost {
  constructor(mcu) {
    this.mcu = mcu;
    this.usb = mcu.usbCtrl;
    this.view = mcu.usbDPRAMView;
    this.clock = mcu.clock;
    this.address = 0;
    this.plugged = true;
    this.suspended = false;
    this.attached = false;          // the firmware enabled its controller
    this.transcript = [];           // {timeUs, what, setup, result, data}
    this.steps = [];
    this.step = null;
    this.reading = [false, false];  // bulk IN polled (port open)
    this.received = [[], []];       // bulk IN bytes per function
    this.onData = [null, null];     // (bytes, timeUs) per function
    this.outQueue = [[], []];       // bulk OUT packets waiting per function
    this.ctlOut = [];               // EP0 OUT packets waiting
    this.ctlIn = false;             // the host issues EP0 IN tokens
    this.selector = new Map();      // `${ep}${in|out}` -> next buffer
    this.busy = false;
    this.busAlarm = this.clock.createAlarm(() => this.#finishTransaction());
    this.stepAlarm = this.clock.createAlarm(() => this.#runStep());
    this.timeoutAlarm = this.clock.createAlarm(() => this.#timeout());
    this.waitDone = null;
    this.waitAlarm = this.clock.createAlarm(() => this.waitDone?.());
    this.pending = null;
    this.usb.DPRAMUpdated = (offset) => this.#dpramWritten(offset);
    this.usb.onUSBEnabled = () => {
      this.attached = true;
      const waiter = this.attachWaiter;
      this.attachWaiter = null;
      waiter?.();
    };
    this.toggle = new Map();          // `${ep}${in|out}` -> the host's next DATA PID
    this.pidErrors = [];              // {ep, isIn, expected, got}
    this.outNaks = [0, 0];            // bulk OUT data waiting while the device had no buffer out
    this.naking = [false, false];
    this.usb.onResetReceived = () => {};
  }

  get timeUs() { return this.clock.nanos / 1000; }

  // ---- the host's script ----

  /** Queues Linux's enumeration, then opens the given ports: [{f, dtr, baud}] */
  enumerate(open = [{ f: USB.CONSOLE, dtr: true, baud: 115200 }, { f: USB.DATA, dtr: true, baud: 921600 }]) {
    this.then({ what: 'wait for attach', run: (done) => { if (this.attached) done(); else this.attachWaiter = done; } });
    this.wait(1000);
    this.busReset();
    this.control('device descriptor (64, address 0)', setupPacket(0x80, 6, 0x0100, 0, 64));
    this.busReset();
    this.then({ what: 'set address 5', setup: setupPacket(0x00, 5, 5, 0, 0), after: () => { this.address = 5; } });
    this.wait(2000);
    this.control('device descriptor', setupPacket(0x80, 6, 0x0100, 0, 18));
    this.control('configuration descriptor (9)', setupPacket(0x80, 6, 0x0200, 0, 9));
    this.control('configuration descriptor', setupPacket(0x80, 6, 0x0200, 0, 255));
    this.control('string 0 (languages)', setupPacket(0x80, 6, 0x0300, 0, 255));
    for (const i of [2, 1, 3, 4]) this.control(`string ${i}`, setupPacket(0x80, 6, 0x0300 | i, 0x0409, 255));
    this.then({ what: 'set configuration 1', setup: setupPacket(0x00, 9, 1, 0, 0), after: () => this.resetToggles() });
    for (const p of open) this.open(p.f, p);
    return this;
  }

  /** Opens a port as cdc-acm does: line coding, control lines, then reads its bulk IN. */
  open(f, { dtr = true, baud = 115200 } = {}) {
    const coding = Uint8Array.from([baud & 0xff, (baud >> 8) & 0xff, (baud >> 16) & 0xff, baud >>> 24, 0, 0, 8]);
    this.control(`set line coding itf ${2 * f}`, setupPacket(0x21, 0x20, 0, 2 * f, 7), coding);
    this.control(`set control lines itf ${2 * f} ${dtr ? 'DTR|RTS' : 'RTS only'}`, setupPacket(0x21, 0x22, dtr ? 3 : 2, 2 * f, 0));
    this.then({ what: `read port ${f}`, run: (done) => { this.reading[f] = true; this.#kickBus(); done(); } });
    return this;
  }

  close(f) {
    this.then({ what: `stop reading port ${f}`, run: (done) => { this.reading[f] = false; done(); } });
    this.control(`set control lines itf ${2 * f} off`, setupPacket(0x21, 0x22, 0, 2 * f, 0));
    return this;
  }

  /** Data toggles of the bulk endpoints back to DATA0 (after SET_CONFIGURATION, USB 2.0 9.1.1.5). */
  resetToggles() {
    for (const f of [USB.CONSOLE, USB.DATA]) {
      this.toggle.set(`${bulkEp(f)}in`, 0);
      this.toggle.set(`${bulkEp(f)}out`, 0);
    }
  }

  control(what, setup, out = null) { return this.then({ what, setup, out }); }
  wait(us) {
    return this.then({ what: `wait ${us} us`, run: (done) => {
      this.waitDone = done;
      this.waitAlarm.schedule(us * 1000);
    } });
  }

  busReset() {
    return this.then({ what: 'bus reset', run: (done) => {
      this.#resetModel();
      this.address = 0;
      this.usb.sieStatus |= SIE_BUS_RESET;
      this.usb.sieStatusUpdated();
      this.waitDone = done;
      this.waitAlarm.schedule(10e6); // reset recovery
    } });
  }

  suspend() {
    return this.then({ what: 'suspend', run: (done) => {
      this.suspended = true;
      this.usb.sieStatus |= SIE_SUSPENDED;
      this.usb.sieStatusUpdated();
      done();
    } });
  }

  resume() {
    return this.then({ what: 'resume', run: (done) => {
      this.suspended = false;
      this.usb.sieStatus = (this.usb.sieStatus & ~SIE_SUSPENDED) | SIE_RESUME;
      this.usb.sieStatusUpdated();
      this.#kickBus();
      done();
    } });
  }

  /** Cable pulled: the host forgets the device; the idle bus looks like a suspend to it. */
  unplug() {
    return this.then({ what: 'unplug', run: (done) => {
      this.plugged = false;
      this.reading = [false, false];
      this.outQueue = [[], []];
      this.usb.sieStatus |= SIE_SUSPENDED;
      this.usb.sieStatusUpdated();
      done();
    } });
  }

  /** Cable back in: a new enumeration from the first reset. */
  replug(open) {
    this.then({ what: 'replug', run: (done) => {
      this.plugged = true;
      this.suspended = false;
      this.usb.sieStatus &= ~SIE_SUSPENDED;
      this.usb.sieStatusUpdated();
      done();
    } });
    return this.enumerate(open);
  }

  /** Bytes for function f's bulk OUT endpoint (sent in 64-byte packets as the device takes them). */
  write(f, bytes) {
    for (let i = 0; i < bytes.length; i += 64) this.outQueue[f].push(Uint8Array.from(bytes.slice(i, i + 64)));
    this.#kickBus();
  }

  then(step) {
    this.steps.push(step);
    this.#kickSteps();
    return this;
  }

  /** True when every queued step has finished. */
  get idle() { return this.step === null && this.steps.length === 0; }

  results(what) { return this.transcript.filter((t) => t.what === what); }

  #kickSteps() {
    if (this.step === null && this.steps.length > 0) this.stepAlarm.schedule(0);
  }

  #runStep() {
    if (this.step !== null || this.steps.length === 0) return;
    const step = this.steps.shift();
    this.step = step;
    const done = (result = 'ok', data = null) => {
      if (this.step !== step) return;
      if (step.what !== 'wait for attach' && !step.what.startsWith('wait ')) {
        this.transcript.push({ timeUs: this.timeUs, what: step.what, setup: step.setup, result, data });
      }
      if (result === 'ok' && step.after) step.after();
      this.step = null;
      this.timeoutAlarm.cancel();
      this.stepAlarm.schedule(20000); // 20 us between host steps
    };
    if (step.run) {
      step.run(done);
      return;
    }
    this.#startControl(step.setup, step.out, done);
  }

  // ---- control transfers ----

  #startControl(setup, out, done) {
    const wLength = setup[6] | (setup[7] << 8);
    const isIn = (setup[0] & 0x80) !== 0;
    this.pending = { isIn, wLength, data: [], done, stage: isIn && wLength > 0 ? 'in' : out ? 'out' : 'status-in' };
    this.ctlOut = [];
    this.ctlIn = false;
    this.usb.epStallArm = 0; // a SETUP clears EP0's stall (4.1.2.7.1)
    this.selector.set('0in', 0);
    this.selector.set('0out', 0);
    this.toggle.set('0in', 1);
    this.toggle.set('0out', 1);
    this.usb.sendSetupPacket(setup);
    this.#holdBus(20000); // the firmware's interrupt re-arms EP0 after a SETUP
    if (this.pending.stage === 'in' || this.pending.stage === 'status-in') this.ctlIn = true;
    else for (let i = 0; i < out.length; i += 64) this.ctlOut.push(Uint8Array.from(out.slice(i, i + 64)));
    this.timeoutAlarm.schedule(TIMEOUT_NS);
    this.#kickBus();
  }

  #ep0In(bytes) {
    const p = this.pending;
    if (!p) return;
    if (p.stage === 'in') {
      p.data.push(...bytes);
      if (bytes.length < 64 || p.data.length >= p.wLength) {
        p.stage = 'status-out';
        this.toggle.set('0out', 1);
        this.ctlIn = false;
        this.ctlOut.push(new Uint8Array(0));
      }
    } else if (p.stage === 'status-in') {
      this.ctlIn = false;
      this.#endControl('ok', bytes.length === 0 ? p.data : null);
    }
  }

  #ep0OutDone() {
    const p = this.pending;
    if (!p) return;
    if (p.stage === 'status-out') this.#endControl('ok', Uint8Array.from(p.data));
    else if (p.stage === 'out' && this.ctlOut.length === 0) {
      p.stage = 'status-in';
      this.ctlIn = true;
    }
  }

  #endControl(result, data) {
    const p = this.pending;
    this.pending = null;
    this.ctlIn = false;
    this.ctlOut = [];
    p.done(result, data);
  }

  #timeout() {
    if (this.pending) this.#endControl('timeout', null);
  }

  // ---- the controller's buffer handling ----

  #resetModel() {
    this.selector.clear();
    this.busy = false;
    this.busAlarm.cancel();
    this.usb.buffStatus = 0;
    this.usb.buffStatusUpdated();
  }

  #dpramWritten(offset) {
    if (offset >= 0x80 && offset < 0x100) {
      const ep = (offset - 0x80) >> 3;
      const key = `${ep}${offset & 4 ? 'out' : 'in'}`;
      if (this.view.getUint32(offset, true) & BUF_RESET) this.selector.set(key, 0);
      this.#kickBus();
    }
  }

  #endpoint(ep, isIn) {
    const ctrlOffset = 0x80 + 8 * ep + (isIn ? 0 : 4);
    if (ep === 0) return { ctrlOffset, double: false, bufOffset: EP0_BUF };
    const epCtrl = this.view.getUint32(8 + 8 * (ep - 1) + (isIn ? 0 : 4), true);
    if ((epCtrl & 0x80000000) === 0) return null;
    return { ctrlOffset, double: (epCtrl & (1 << 30)) !== 0, bufOffset: epCtrl & 0xffc0 };
  }

  /** The next transaction the host would make and the device can answer, or null. */
  #nextTransaction() {
    if (!this.plugged || this.suspended) return null;
    if ((this.usb.addrEndp & 0x7f) !== this.address) return null; // the device would not answer
    const candidates = [];
    if (this.pending) {
      if (this.ctlIn) candidates.push({ ep: 0, isIn: true });
      if (this.ctlOut.length > 0) candidates.push({ ep: 0, isIn: false, data: this.ctlOut[0] });
    }
    for (const f of [USB.CONSOLE, USB.DATA]) {
      if (this.reading[f]) candidates.push({ ep: bulkEp(f), isIn: true, f });
      if (this.outQueue[f].length > 0) candidates.push({ ep: bulkEp(f), isIn: false, f, data: this.outQueue[f][0] });
    }
    const offered = [false, false];
    for (const c of candidates) {
      const e = this.#endpoint(c.ep, c.isIn);
      if (!e) continue;
      const ctrl = this.view.getUint32(e.ctrlOffset, true);
      const stallArmed = c.ep !== 0 || (this.usb.epStallArm & (c.isIn ? 1 : 2)) !== 0;
      if ((ctrl & BUF_STALL) && stallArmed) return { ...c, stall: true };
      const key = `${c.ep}${c.isIn ? 'in' : 'out'}`;
      const buffer = e.double ? (this.selector.get(key) ?? 0) : 0;
      const half = (ctrl >>> (16 * buffer)) & 0xffff;
      if (half & BUF_AVAILABLE) {
        if (!c.isIn && c.f !== undefined) this.naking[c.f] = false;
        return { ...c, e, key, buffer };
      }
      if (!c.isIn && c.f !== undefined) offered[c.f] = true;
    }
    // OUT data the device would NAK now: one NAK episode per stretch without a buffer.
    for (const f of [USB.CONSOLE, USB.DATA]) {
      if (offered[f] && !this.naking[f]) this.outNaks[f]++;
      this.naking[f] = offered[f];
    }
    return null;
  }

  #holdBus(ns) {
    this.busAlarm.cancel();
    this.busy = true;
    this.current = { hold: true };
    this.busAlarm.schedule(ns);
  }

  #kickBus() {
    if (this.busy) return;
    const t = this.#nextTransaction();
    if (!t) return;
    this.busy = true;
    this.current = t;
    const bytes = t.stall ? 0 : t.isIn ? ((this.view.getUint32(t.e.ctrlOffset, true) >>> (16 * t.buffer)) & LEN_MASK) : t.data.length;
    this.busAlarm.schedule(packetNs(bytes));
  }

  #finishTransaction() {
    this.busy = false;
    const t = this.current;
    this.current = null;
    if (t.hold) { this.#kickBus(); return; }
    if (t.stall) {
      if (t.ep === 0 && this.pending) this.#endControl('stall', null);
      else if (t.f !== undefined) this.reading[t.f] = false; // a halted endpoint: the read fails
      this.#kickBus();
      return;
    }
    // The buffer may have been taken back since the transaction started.
    const ctrl = this.view.getUint32(t.e.ctrlOffset, true);
    const shift = 16 * t.buffer;
    let half = (ctrl >>> shift) & 0xffff;
    if ((half & BUF_AVAILABLE) === 0) { this.#kickBus(); return; }
    const bufAt = t.e.bufOffset + 64 * t.buffer;
    const pid = (half >> 13) & 1;
    const expected = this.toggle.get(t.key) ?? 0;
    if (pid !== expected) this.pidErrors.push({ ep: t.ep, isIn: t.isIn, expected, got: pid, timeUs: this.timeUs });
    this.toggle.set(t.key, expected ^ 1);
    let payload = null;
    if (t.isIn) {
      const len = half & LEN_MASK;
      payload = this.mcu.usbDPRAM.slice(bufAt, bufAt + len);
      half &= ~(BUF_AVAILABLE | BUF_FULL);
    } else {
      const room = half & LEN_MASK;
      const n = Math.min(room, t.data.length);
      this.mcu.usbDPRAM.set(t.data.subarray(0, n), bufAt);
      half = (half & ~(BUF_AVAILABLE | LEN_MASK)) | BUF_FULL | n;
      if (t.ep === 0) this.ctlOut.shift(); else this.outQueue[t.f].shift();
    }
    const mask = 0xffff << shift;
    this.view.setUint32(t.e.ctrlOffset, ((ctrl & ~mask) | (half << shift)) >>> 0, true);
    if (t.e.double) this.selector.set(t.key, t.buffer ^ 1);
    this.usb.indicateBufferReady(t.ep, !t.isIn);
    if (t.ep === 0) {
      if (t.isIn) this.#ep0In(payload); else this.#ep0OutDone();
    } else if (t.isIn) {
      this.received[t.f].push(...payload);
      this.onData[t.f]?.(payload, this.timeUs);
    }
    this.#kickBus();
  }
}
