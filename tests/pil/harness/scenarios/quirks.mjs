// PIL check "quirks": the rp2040js behaviours the harness and the firmware's PIL setup work
// around, each probed directly on a fresh emulator (no firmware needed). Every check asserts
// that the quirk is still there, as in the pinned rp2040js 1.4.1; when an upgrade changes one,
// its check fails naming the quirk and the workaround to revisit. Each probe also has a control
// showing that the probe itself works (so a quirk is not "present" because a register was
// set up wrong).
import { readFileSync } from 'node:fs';

import { RP2040 } from 'rp2040js';

import { check, finish } from '../lib/check.mjs';

const version = JSON.parse(readFileSync(new URL('../node_modules/rp2040js/package.json', import.meta.url))).version;
console.log(`rp2040js ${version}`);

const IO_BANK0 = 0x40014000;
const PADS_BANK0 = 0x4001c000;
const SIO_GPIO_IN = 0xd0000004;
const PWM_CH0 = 0x40050000;
const UART0 = 0x40034000;
const SYST_CSR = 0xe000e010;
const SYST_RVR = 0xe000e014;
const SYST_CVR = 0xe000e018;
const FUNC_PWM = 4;
const FUNC_SIO = 5;
const PAD_IE = 1 << 6;
const PAD_PUE = 1 << 3;

const gpioCtrl = (pin) => IO_BANK0 + 8 * pin + 4;
const pad = (pin) => PADS_BANK0 + 4 + 4 * pin;

function quirk(name, present, workaround) {
  console.log(`${present ? 'present' : 'GONE'}: ${name}`);
  check(present, `rp2040js ${version} no longer has the quirk "${name}": revisit ${workaround}`);
}

function control(ok, what) { check(ok, `probe control: ${what}`); }

function fresh() {
  const mcu = new RP2040();
  mcu.logger = { debug() {}, info() {}, warn() {}, error() {} };
  return mcu;
}

{
  const mcu = fresh();
  quirk('no bootrom (ROM reads 0, no "Mu" magic at 0x10)',
        mcu.readUint32(0x00) === 0 && mcu.readUint32(0x10) === 0,
        'lib/bench.mjs #load, which does the bootrom\'s flash boot itself (boot2 CRC, copy to SRAM, SP/PC)');
}
{
  const mcu = fresh();
  const value = mcu.readUint32(pad(6));
  quirk(`pads reset with input disabled (PADS_BANK0 GPIO6 = 0x${value.toString(16)}, datasheet 0x56)`,
        (value & PAD_IE) === 0,
        'the firmware\'s explicit pad setup (rp2040/src/gpio.c) is then untested by the emulator; keep it');
  mcu.writeUint32(pad(6), 0x56);
  control(mcu.readUint32(pad(6)) === 0x56, 'a pad register reads back what was written');
}
{
  const mcu = fresh();
  mcu.writeUint32(gpioCtrl(6), FUNC_SIO);
  mcu.writeUint32(pad(6), PAD_IE | PAD_PUE);
  quirk('a pull-up produces no input level (undriven GPIO6 with pull-up reads 0)',
        ((mcu.readUint32(SIO_GPIO_IN) >> 6) & 1) === 0,
        'lib/bench.mjs, which drives every encoder input itself (low at start, then the plant\'s edges)');
  mcu.gpio[6].setInputValue(true);
  control(((mcu.readUint32(SIO_GPIO_IN) >> 6) & 1) === 1, 'a driven-high GPIO6 reads 1');
}
{
  const mcu = fresh();
  mcu.writeUint32(gpioCtrl(1), FUNC_PWM); // slice 0 channel B
  mcu.writeUint32(pad(1), PAD_IE);
  mcu.writeUint32(PWM_CH0 + 0x04, 1 << 4); // DIV = 1
  mcu.writeUint32(PWM_CH0 + 0x00, (2 << 4) | 1); // DIVMODE rising edge of B, EN
  for (let i = 0; i < 10; i++) {
    mcu.gpio[1].setInputValue(true);
    mcu.gpio[1].setInputValue(false);
  }
  const counted = mcu.readUint32(PWM_CH0 + 0x08);
  quirk(`PWM B-pin edge counting ignores the input (10 rising edges counted ${counted})`,
        counted === 0,
        'the choice to count encoders in the GPIO edge interrupt (rp2040/src/encoders.c), not with PWM counters');
  mcu.writeUint32(PWM_CH0 + 0x00, 1); // free-running
  mcu.clock.tick(8000); // 1000 cycles
  control(mcu.readUint32(PWM_CH0 + 0x08) > 0, 'the same slice free-running counts clock cycles');
}
{
  const mcu = fresh();
  mcu.writeUint32(SYST_RVR, 1000);
  mcu.writeUint32(SYST_CVR, 0);
  mcu.writeUint32(SYST_CSR, 0b111); // enable, interrupt, processor clock
  mcu.core.waiting = true; // as after WFI
  mcu.clock.tick(20000); // 2500 cycles: the counter wraps twice
  quirk('SysTick does not wake the core from WFI (pending, still waiting)',
        mcu.core.pendingSystick === true && mcu.core.waiting === true,
        'lib/bench.mjs run(), which checks for interrupts after every WFI skip');
  control(mcu.core.checkForInterrupts() && mcu.core.pendingSystick === false,
          'the bench\'s interrupt check takes the pending SysTick');
}
{
  const mcu = fresh();
  mcu.writeUint32(UART0 + 0x2c, 0x70); // LCR_H: 8 bits, FIFO on
  mcu.writeUint32(UART0 + 0x30, 0x301); // CR: UARTEN, TXE, RXE
  const sent = [];
  mcu.uart[0].onByte = (b) => sent.push(b);
  const t0 = mcu.clock.nanos;
  [0x11, 0x22, 0x33].forEach((b) => mcu.uart[0].feedByte(b));
  const received = [0, 1, 2].map(() => mcu.readUint32(UART0) & 0xff);
  mcu.writeUint32(UART0, 0x44);
  mcu.writeUint32(UART0, 0x55);
  quirk('the UART has no baud timing (bytes in and out take no simulated time)',
        mcu.clock.nanos === t0 && received.join() === '17,34,51' && sent.join() === '68,85',
        'lib/bench.mjs sendBytes (paces host bytes at 10 bits per 921600 baud) and frame times (taken at the TX write)');
}
{
  const mcu = fresh();
  const DPRAM = 0x50100000;
  const sent = [];
  mcu.usbCtrl.onEndpointWrite = (ep, bytes) => sent.push([ep, bytes.length]);
  // EP2 IN double-buffered, bulk, buffers at 0x280 / 0x2C0; only buffer 1 handed over (3 bytes).
  mcu.writeUint32(DPRAM + 0x10, (1 << 31) | (1 << 30) | (1 << 29) | (2 << 26) | 0x280);
  mcu.writeUint32(DPRAM + 0x90, ((1 << 15) | (1 << 10) | 3) << 16);
  mcu.clock.tick(100000);
  quirk(`double-buffered USB endpoints: a buffer 1 handed over alone is never sent (${sent.length} packets)`,
        sent.length === 0,
        'lib/usb_host.mjs, which replaces RPUSBController.DPRAMUpdated with a datasheet model of buffer handling');
  mcu.writeUint32(DPRAM + 0x90, (1 << 15) | (1 << 10) | 3);
  mcu.clock.tick(100000);
  control(sent.length === 1 && sent[0][0] === 2 && sent[0][1] === 3, 'buffer 0 of the same endpoint is sent');
}
{
  const mcu = fresh();
  quirk(`clocks already run at 125 MHz out of reset (clk_sys ${mcu.clkSys / 1e6} MHz)`,
        mcu.clkSys === 125e6,
        'the README\'s "what the emulator cannot check" (the clock tree) and the bench\'s cycle timing');
}
finish('pil_quirks');
