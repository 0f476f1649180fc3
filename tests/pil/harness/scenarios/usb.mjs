// PIL scenario "usb": the firmware's USB device as a host sees it, and everything a host or a
// cable can do wrong. No plant: the wheels stand still.
//   1. Enumeration (Linux's sequence, lib/usb_host.mjs): every step answered; every descriptor
//      field the host and the MBot udev rules use equals the stock firmware's (2e8a:000b, IADs,
//      interfaces 0/1 console and 2/3 data, "Board CDC 2x" on interfaces 0 and 2); every packet
//      with the right DATA0/DATA1 PID. The transcript is printed.
//   2. Unsupported and malformed requests: each answered with a STALL (not a timeout), and the
//      next request works; the protocol keeps flowing.
//   3. A host that writes 300 requests at once (3 KB, three times the firmware's receive ring):
//      the OUT endpoint NAKs while the ring is full (flow control), all 300 answered, in order;
//      nothing reported lost; loop intervals stay under 10.25 ms.
//   4. Suspend for 0.3 s: no traffic; the firmware keeps its loop; after resume the frames flow
//      again and the console reports the frames dropped while the host did not read, by count.
//   5. SET_CONFIGURATION 0, then 1 and the port reopened: the data flows again. An endpoint halted
//      by SET_FEATURE answers STALL; CLEAR_FEATURE restarts it at DATA0.
//   6. The cable pulled in the middle of a frame and plugged in again 2.1 s later: the firmware
//      ran on meanwhile; the device enumerates again, announces itself (banner), counts the cut
//      frame as a bad checksum and answers the next request.
//   7. A host that opens the data port with DTR low: the firmware sends nothing on it but acts
//      on its commands (a wheel duty command moves the PWM pins); raising DTR brings the banner.
import { readFileSync } from 'node:fs';

import { MbotBench } from '../lib/bench.mjs';
import { check, finish } from '../lib/check.mjs';
import { scenarioArgs } from '../lib/cli.mjs';
import { TOPIC, decodeCalibData, decodeStatus, encodeFrame } from '../lib/frames.mjs';
import { calibRequest, wheelDutyCmd } from '../lib/messages.mjs';
import { SpeedReport, printLoopTiming } from '../lib/report.mjs';
import { USB, setupPacket } from '../lib/usb_host.mjs';
import { parseConfig, parseDevice, stockMismatches, stringOf } from '../lib/usb_descriptors.mjs';

const args = scenarioArgs();
const uf2 = readFileSync(args.uf2);
const speed = new SpeedReport('usb');

/** Runs until the host's queued steps are done (or maxS). */
function settle(bench, maxS = 1) {
  const end = bench.timeUs + maxS * 1e6;
  while (!bench.usbHost.idle && bench.timeUs < end) bench.run(0.002);
}
const hex = (a) => (a ? Array.from(a, (b) => b.toString(16).padStart(2, '0')).join(' ') : '');

// ---- 1. enumeration ----
const bench = new MbotBench(uf2);
const host = bench.usbHost;
settle(bench, 0.5);
bench.run(0.05);
console.log('enumeration transcript (ms, step, result, bytes):');
for (const t of host.transcript) {
  console.log(`  ${(t.timeUs / 1000).toFixed(3).padStart(8)}  ${t.what.padEnd(34)} ${t.result.padEnd(7)} ${t.data ? t.data.length : ''}`);
}
check(host.transcript.length >= 19 && host.transcript.every((t) => t.result === 'ok'), 'every enumeration step answered');
const data = (what) => host.results(what).at(-1)?.data;
const device = parseDevice(data('device descriptor'));
const configBytes = data('configuration descriptor');
const config = parseConfig(configBytes);
const strings = {};
for (const i of [1, 2, 3, 4]) strings[i] = stringOf(data(`string ${i}`));
console.log(`device descriptor: ${hex(data('device descriptor'))}`);
console.log(`configuration descriptor (${configBytes.length} bytes): ${hex(configBytes)}`);
console.log(`strings: ${JSON.stringify(strings)}; languages ${hex(data('string 0 (languages)'))}`);
const mismatches = stockMismatches(device, config, strings);
for (const m of mismatches) console.log(`  mismatch: ${m}`);
check(mismatches.length === 0, 'enumerates as the stock MBot firmware (ids, classes, interfaces, strings, endpoints)');
check(hex(data('device descriptor (64, address 0)')) === hex(data('device descriptor')), 'the 64-byte request at address 0 got the 18-byte descriptor');
check(bench.usbHost.usb.addrEndp === 5, `the device answers at the address it was given (ADDR_ENDP ${bench.usbHost.usb.addrEndp})`);
check(bench.framesOf(TOPIC.BOOT_BANNER).length === 1 && bench.frames[0].topic === TOPIC.BOOT_BANNER,
      'the data port starts with the banner once opened');

// ---- 2. unsupported and malformed requests ----
const BAD = [
  ['device qualifier', setupPacket(0x80, 6, 0x0600, 0, 10)],
  ['string 9', setupPacket(0x80, 6, 0x0309, 0x0409, 255)],
  ['configuration index 1', setupPacket(0x80, 6, 0x0201, 0, 9)],
  ['GET_DESCRIPTOR as OUT', setupPacket(0x00, 6, 0x0100, 0, 18)],
  ['SET_ADDRESS 200', setupPacket(0x00, 5, 200, 0, 0)],
  ['SET_CONFIGURATION 2', setupPacket(0x00, 9, 2, 0, 0)],
  ['remote wakeup', setupPacket(0x00, 3, 1, 0, 0)],
  ['vendor request', setupPacket(0xc0, 1, 0, 0, 4)],
  ['class request to interface 3', setupPacket(0x21, 0x22, 3, 3, 0)],
  ['unknown class request', setupPacket(0xa1, 0x7f, 0, 2, 8)],
  ['endpoint 0x85', setupPacket(0x82, 0, 0, 0x85, 2)],
  ['alternate setting 1', setupPacket(0x01, 11, 1, 1, 0)],
];
const framesBefore = bench.frames.length;
const badStartUs = bench.timeUs;
for (const [what, setup] of BAD) {
  host.control(`bad: ${what}`, setup);
  host.control(`after: ${what}`, setupPacket(0x80, 6, 0x0100, 0, 18));
}
host.control('bad: line coding with 9 data bits', setupPacket(0x21, 0x20, 0, 2, 7), Uint8Array.from([0, 0x10, 0x0e, 0, 0, 0, 9]));
host.control('get line coding itf 2', setupPacket(0xa1, 0x21, 0, 2, 7));
settle(bench, 1);
bench.run(0.05);
const bad = host.transcript.filter((t) => t.what.startsWith('bad: '));
console.log(`bad requests: ${bad.map((t) => `${t.what.slice(5)} -> ${t.result}`).join('; ')}`);
check(bad.length === BAD.length + 1 && bad.every((t) => t.result === 'stall'), 'every unsupported or malformed request is STALLed (no timeout)');
check(host.transcript.filter((t) => t.what.startsWith('after: ')).every((t) => t.result === 'ok' && t.data.length === 18),
      'the request after each STALL is answered');
check(hex(data('get line coding itf 2')) === '00 10 0e 00 00 00 08', `line coding kept (921600 8N1; got ${hex(data('get line coding itf 2'))})`);
check(bench.frames.length > framesBefore + 12, `telemetry kept flowing on the data port (${bench.frames.length - framesBefore} frames in ${((bench.timeUs - badStartUs) / 1000).toFixed(1)} ms)`);

// ---- 3. a flood of requests ----
const N = 300;
const flood = [];
for (let i = 0; i < N; i++) flood.push(...encodeFrame(TOPIC.CALIB_REQUEST, calibRequest(1000 + i)));
const floodStartUs = bench.timeUs;
bench.sendBytes(flood);
bench.run(1.1);
const answers = bench.framesOf(TOPIC.CALIB_DATA).map((f) => decodeCalibData(f.payload).requestId).filter((id) => id >= 1000);
console.log(`flood: ${flood.length} bytes, ${answers.length} of ${N} answered; console: ${JSON.stringify(bench.consoleText.split('\r\n').filter((l) => /^(fault|note)/.test(l)))}`);
console.log(`flood: the device NAKed the host's OUT data ${host.outNaks[USB.DATA]} times (receive ring full: flow control)`);
check(host.outNaks[USB.DATA] > 0, 'the flood outran the loop: the OUT endpoint NAKed (flow control engaged)');
check(answers.length === N && answers.every((id, i) => id === 1000 + i), 'every request of the flood answered, in order');
check(!/fault: .*(lost|dropped)/.test(bench.consoleText), 'nothing reported lost or dropped');
check(/note: host input paused by flow control/.test(bench.consoleText), 'the console notes the flow control');
const floodStatus = decodeStatus(bench.framesOf(TOPIC.STATUS).filter((f) => f.timeUs > floodStartUs).at(-1).payload);
// A loop tick waits for the 16-byte chunk being parsed (main.c receive_pending): each chunk
// here holds 1-2 requests, each answered at once.
check(floodStatus.loopOverruns === 0 && floodStatus.loopPeriodMaxUs <= 10250, `loop kept its period within 0.25 ms (longest interval ${floodStatus.loopPeriodMaxUs} us)`);

// ---- 4. suspend / resume ----
host.suspend();
settle(bench);
const suspendUs = bench.timeUs;
bench.run(0.3);
const duringSuspend = bench.frames.filter((f) => f.timeUs > suspendUs).length;
host.resume();
settle(bench);
const resumeUs = bench.timeUs;
bench.run(1.2);
const after = bench.frames.filter((f) => f.timeUs > resumeUs);
const firstAfterMs = after.length > 0 ? (after[0].timeUs - resumeUs) / 1000 : NaN;
const droppedLine = bench.consoleText.split('\r\n').find((l) => l.includes('host link full'));
console.log(`suspend: ${duringSuspend} frames while suspended, first frame ${firstAfterMs.toFixed(2)} ms after resume; console: "${droppedLine}"`);
check(duringSuspend === 0, 'no traffic while suspended');
check(after.length > 100 && firstAfterMs < 20, 'frames flow again after resume');
check(droppedLine !== undefined, 'the console counts the frames dropped while the host was away');
const resumedStatus = decodeStatus(after.filter((f) => f.topic === TOPIC.STATUS).at(-1).payload);
check(resumedStatus.loopOverruns === 0, 'the loop ran on through the suspend');

// ---- 5. SET_CONFIGURATION 0, then 1 ----
host.control('set configuration 0', setupPacket(0x00, 9, 0, 0, 0));
host.then({ what: 'stop reading', run: (done) => { host.reading = [false, false]; done(); } });
host.then({ what: 'set configuration 1 again', setup: setupPacket(0x00, 9, 1, 0, 0), after: () => host.resetToggles() });
host.open(USB.DATA, { baud: 921600 });
settle(bench);
bench.run(0.1);
const reconfUs = host.results('set configuration 1 again')[0].timeUs;
const afterReconf = bench.frames.filter((f) => f.timeUs > reconfUs);
console.log(`reconfiguration: ${host.transcript.slice(-5).map((t) => `${t.what} ${t.result}`).join('; ')}; ${afterReconf.length} frames after, first ${afterReconf[0]?.topic}`);
check(host.results('set configuration 0')[0]?.result === 'ok' && afterReconf.length > 20 && afterReconf[0].topic === TOPIC.BOOT_BANNER,
      'deconfigured and configured again: the data port announces itself and flows');

// ---- 5b. endpoint halt: SET_FEATURE(ENDPOINT_HALT) on 0x84 stalls the host's reads; after
// CLEAR_FEATURE the endpoint restarts at DATA0 and the data flows again ----
host.control('halt 0x84', setupPacket(0x02, 3, 0, 0x84, 0));
host.control('status 0x84 halted', setupPacket(0x82, 0, 0, 0x84, 2));
host.wait(50000);
host.then({ what: 'reads stalled?', run: (done) => done(host.reading[USB.DATA] ? 'still reading' : 'ok') });
host.then({ what: 'clear halt 0x84', setup: setupPacket(0x02, 1, 0, 0x84, 0),
  after: () => { host.toggle.set('4in', 0); host.reading[USB.DATA] = true; } });
settle(bench);
const unhaltUs = bench.timeUs;
bench.run(0.05);
check(hex(data('status 0x84 halted')) === '01 00' && host.results('reads stalled?')[0]?.result === 'ok',
      'a halted bulk IN endpoint answers the host with STALL');
check(bench.frames.filter((f) => f.timeUs > unhaltUs).length > 10 && host.pidErrors.length === 0,
      'after CLEAR_FEATURE(HALT) the data flows again from DATA0');

// ---- 6. cable pulled mid-frame ----
const half = encodeFrame(TOPIC.CALIB_REQUEST, calibRequest(4242)).slice(0, 5);
bench.sendBytes(half);
bench.run(0.01);
host.unplug();
settle(bench);
const ledBefore = bench.ledEdges;
const statusesBefore = bench.framesOf(TOPIC.STATUS).length;
bench.run(2.1); // the LED pattern repeats every 2 s
check(bench.ledEdges > ledBefore && bench.framesOf(TOPIC.STATUS).length === statusesBefore,
      'unplugged: the firmware runs on (LED blinking), nothing reaches the host');
const resetsBefore = host.transcript.filter((t) => t.what === 'bus reset').length;
host.replug();
settle(bench, 1);
bench.run(0.05);
const replugUs = bench.timeUs;
bench.sendFrame(TOPIC.CALIB_REQUEST, calibRequest(4343));
bench.run(1.1);
const second = host.transcript.slice(-19);
check(host.transcript.filter((t) => t.what === 'bus reset').length === resetsBefore + 2 && second.every((t) => t.result === 'ok'),
      'after the replug the device enumerates again');
const replies = bench.framesOf(TOPIC.CALIB_DATA).filter((f) => f.timeUs > replugUs).map((f) => decodeCalibData(f.payload).requestId);
check(replies.includes(4343) && !replies.includes(4242), `the request after the replug is answered, the cut one is not (${replies})`);
const replugStatus = decodeStatus(bench.framesOf(TOPIC.STATUS).at(-1).payload);
check(replugStatus.loopOverruns === 0 && replugStatus.loopPeriodMaxUs <= 10250 && replugStatus.rx.badPayloadChecksum >= 1,
      `after the replug: the loop kept its period, the cut frame counted (bad payload checksums ${replugStatus.rx.badPayloadChecksum})`);
check(host.pidErrors.length === 0, `every packet had the expected DATA0/DATA1 PID (${JSON.stringify(host.pidErrors.slice(0, 3))})`);
printLoopTiming('usb', decodeStatus(bench.framesOf(TOPIC.STATUS).at(-1).payload));
speed.add(bench.timeUs / 1e6);

// ---- 7. DTR low ----
const quiet = new MbotBench(uf2, { usbOpen: [{ f: USB.CONSOLE, dtr: true }, { f: USB.DATA, dtr: false, baud: 921600 }] });
settle(quiet, 0.5);
quiet.run(0.2);
check(quiet.frames.length === 0, `DTR low: the firmware sends nothing on the data port (${quiet.frames.length} frames)`);
quiet.sendFrame(TOPIC.WHEEL_DUTY_CMD, wheelDutyCmd(0.3, 0.3));
quiet.run(0.05);
const duty = quiet.wheelDuty();
check(Math.abs(duty.left - 0.3) < 0.01 && Math.abs(duty.right - 0.3) < 0.01, `DTR low: commands are acted on (wheel duty ${duty.left.toFixed(3)}, ${duty.right.toFixed(3)})`);
quiet.usbHost.control('set control lines itf 2 DTR|RTS', setupPacket(0x21, 0x22, 3, 2, 0));
settle(quiet);
quiet.run(0.05);
check(quiet.frames.length > 0 && quiet.frames[0].topic === TOPIC.BOOT_BANNER, 'raising DTR brings the banner, then telemetry');
speed.add(quiet.timeUs / 1e6);
speed.print();
finish('pil_usb');
