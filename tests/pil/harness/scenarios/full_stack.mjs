// PIL scenario "full_stack": the whole robot stack with the emulated firmware in place of the
// board. A host program commands a drive over LCM; mbot_bridge relays it through a
// pseudo-terminal to the emulated firmware, whose wheels are the simulator's (the plant); the
// firmware's odometry comes back the same way and arrives on LCM.
//
//   mbot-pil-drive-host --LCM tcpq--> hub (127.0.0.1, in this process) --> mbot_bridge
//     --> /dev/pts/N (mbot-pil-pty) --> the USB host --> data function OUT ... firmware ... PWM/DIR
//     pins --> plant --> encoder pins and IMU ... firmware --> data function IN --> the USB host
//     --> pty --> mbot_bridge --> ODOMETRY
//     on LCM --> the host program prints it.
//
// The bridge and the host program run on wall time, so here (only) the emulator is paced to
// wall time: it runs in 2 ms slices and sleeps whenever it is ahead of the wall clock (on a
// loaded machine it falls behind). The host times its script by the robot's clock (--clock
// odometry: ODOMETRY messages received, 100 per firmware second), so the drive is the same in
// simulated time however fast the emulator runs, and nothing asserted depends on the ratio.
// The ideal robot (no model error or noise): this scenario checks the plumbing; odometry
// against a robot that differs from the firmware's model is the odometry scenario's.
//   Drive: forward 0.25 m/s 2 s, turn 1 rad/s 1.6 s, forward 0.25 m/s 2 s, stop 1 s; commands
//   at 20 Hz (robot time) once the host has seen ODOMETRY.
//   1. Every MBOT_MOTOR_COMMAND the host published reached the hub (the host delivers what it
//      published before it exits) and the firmware as a velocity frame; the hub saw no socket
//      error (a connection reset discards what a client still had queued).
//   2. The ODOMETRY the host received is exactly the firmware's odometry frames, a contiguous
//      run, none lost or changed; the firmware saw the bridge's time sync.
//   3. The robot drove and turned (plant truth), and every ODOMETRY the host received is within
//      5 mm and 0.01 rad of the truth at the instant the firmware sent it. (The segments are
//      timed by the host on the wall clock, so on a loaded machine their simulated lengths vary:
//      nothing asserts where the robot ends up.)
//   4. No frame errors on the firmware's side; mbot_bridge exits cleanly on SIGTERM.
import { spawn } from 'node:child_process';
import { setTimeout as sleep } from 'node:timers/promises';

import { calibRecord } from '../lib/calib.mjs';
import { check, finish } from '../lib/check.mjs';
import { required, scenarioArgs } from '../lib/cli.mjs';
import { FrameParser, TOPIC, decodeOdometry, decodeStatus } from '../lib/frames.mjs';
import { LcmTcpHub } from '../lib/lcm_hub.mjs';
import { PtyLink } from '../lib/pty_link.mjs';
import { SpeedReport, printLoopTiming } from '../lib/report.mjs';
import { Rig } from '../lib/rig.mjs';
import { poseError, truthAt } from '../lib/truth.mjs';

const SLICE_S = 0.002;
const SIM_LIMIT_S = 90; // a hung host program ends the scenario here (simulated time)
// After the host exits, the emulation goes on until its last commands have come through (or
// this much simulated time has passed): on a loaded machine they may still be on their way.
const DRAIN_LIMIT_S = 5;
const SEGMENTS = ['0.25,0,2', '0,1.0,1.6', '0.25,0,2'];

const args = scenarioArgs();
const speed = new SpeedReport('full_stack');
const hub = await LcmTcpHub.start();
const link = await PtyLink.start(required(args, 'pty'));
const rig = new Rig({ ...args, noise: 'ideal' }, { fram: (plant) => calibRecord(plant.fits), truthPeriodUs: 10000 });
const { bench, coupling } = rig;

const output = (child, sink) => child.on('data', (chunk) => sink.push(chunk.toString()));
const bridgeLog = [];
const bridge = spawn(required(args, 'bridge'), ['--device', link.device, '--baud', '921600',
  '--lcm-url', hub.url, '--stats-period', '2'], { stdio: ['ignore', 'ignore', 'pipe'] });
output(bridge.stderr, bridgeLog);
const bridgeExit = new Promise((resolve) => bridge.on('exit', (code, signal) => resolve({ code, signal })));
const hostOut = [];
const hostErr = [];
const host = spawn(required(args, 'driveHost'), ['--lcm-url', hub.url, '--clock', 'odometry', '--rate-hz', '20',
  '--settle', '1.0', '--link-timeout', '30', ...SEGMENTS.flatMap((s) => ['--segment', s])],
{ stdio: ['ignore', 'pipe', 'pipe'] });
output(host.stdout, hostOut);
output(host.stderr, hostErr);
let hostResult = null;
host.on('close', (code, signal) => { hostResult = { code, signal }; }); // after its output ended
const hostCommands = () => Number(/done commands=(\d+)/.exec(hostOut.join(''))?.[1] ?? NaN);

// The paced loop: emulate a slice, move bytes across the pty, sleep while ahead of the wall.
const toFirmware = new FrameParser();
const commandFrames = [];
let forwarded = 0;
const wallStartMs = performance.now();
let velocityFrames = 0;
let endS = SIM_LIMIT_S;
while (rig.timeS < endS && !(hostResult !== null && velocityFrames >= hostCommands())) {
  if (hostResult !== null && endS === SIM_LIMIT_S) endS = rig.timeS + DRAIN_LIMIT_S;
  bench.run(SLICE_S);
  link.write(bench.rxBytes.slice(forwarded));
  forwarded = bench.rxBytes.length;
  const fromHost = link.take();
  if (fromHost.length > 0) {
    bench.sendBytes(fromHost);
    for (const f of toFirmware.push(fromHost)) {
      commandFrames.push(f.topic);
      if (f.topic === TOPIC.VELOCITY_CMD) velocityFrames++;
    }
  }
  const aheadMs = rig.timeS * 1000 - (performance.now() - wallStartMs);
  if (aheadMs > 0) await sleep(aheadMs);
  else await new Promise((resolve) => setImmediate(resolve));
}
const wallS = (performance.now() - wallStartMs) / 1000;
bridge.kill('SIGTERM');
const bridgeEnd = await bridgeExit;
link.close();
hub.close();

console.log(`emulated ${rig.timeS.toFixed(2)} s in ${wallS.toFixed(2)} s wall, paced to the wall clock ` +
            `(${(rig.timeS / wallS).toFixed(2)} emulated s per wall s)`);
console.log(`hub: ${[...hub.published].map(([c, n]) => `${c} ${n}`).join(', ')}`);
if (hostErr.length > 0) console.log(`drive host: ${hostErr.join('').trim()}`);
console.log(`mbot_bridge, last lines:\n  ${bridgeLog.join('').trim().split('\n').slice(-2).join('\n  ')}`);
check(hostResult !== null && hostResult.code === 0, `the host program finished its drive (${JSON.stringify(hostResult)})`);

const lines = hostOut.join('').trim().split('\n');
const done = Object.fromEntries((lines.at(-1) ?? '').split(' ').slice(1).map((kv) => kv.split('=')).map(([k, v]) => [k, Number(v)]));
// [utime_us (BigInt), x, y, theta] of each ODOMETRY the host received.
const received = lines.filter((l) => l.startsWith('odometry ')).map((l) => {
  const [, utime, ...pose] = l.split(' ');
  return [BigInt(utime), ...pose.map(Number)];
});
console.log(`host: ${done.commands} commands published, ${received.length} ODOMETRY received; ` +
            `firmware got ${velocityFrames} velocity frames, ${commandFrames.filter((t) => t === TOPIC.TIMESYNC).length} time syncs`);
const hubCommands = hub.published.get('MBOT_MOTOR_COMMAND') ?? 0;
check(hubCommands === done.commands, `the hub received every MBOT_MOTOR_COMMAND the host published (hub ${hubCommands}, host ${done.commands})`);
check(done.commands > 100 && velocityFrames === done.commands, 'every MBOT_MOTOR_COMMAND reached the firmware as a velocity frame');
check(hub.errors.length === 0, `no socket errors at the LCM hub (${hub.errors.join('; ') || 'none'})`);

const sentFrames = bench.framesOf(TOPIC.ODOMETRY);
const sent = sentFrames.map((f) => decodeOdometry(f.payload));
const f32 = (x) => Math.fround(x);
const same = (o, r) => o.utimeUs === r[0] && f32(o.x) === f32(r[1]) && f32(o.y) === f32(r[2]) && f32(o.theta) === f32(r[3]);
const runsFrom = (i) => received.every((r, k) => i + k < sent.length && same(sent[i + k], r));
const first = received.length > 0 ? sent.findIndex((o, i) => same(o, received[0]) && runsFrom(i)) : -1;
const contiguous = first >= 0;
check(received.length > 600 && contiguous,
      `ODOMETRY on LCM is the firmware's odometry, contiguous and unchanged (${received.length} messages)`);
const statuses = bench.framesOf(TOPIC.STATUS).map((f) => decodeStatus(f.payload));
const status = statuses.at(-1);
check(status.timeSynced, 'the firmware took the bridge\'s time sync');
const rx = status.rx;
check(rx.skippedBytes + rx.badLengthChecksum + rx.oversize + rx.badPayloadChecksum + rx.unknownTopic + rx.decodeFailures === 0,
      `no frame errors at the firmware (${JSON.stringify(rx)})`);

// Each message against the truth when its frame left the firmware (<= 0.6 ms after the loop
// computed it: < 0.2 mm and 0.6 mrad at this drive's speeds).
let maxPositionM = 0;
let maxHeadingRad = 0;
if (contiguous) {
  received.forEach((r, i) => {
    const t = truthAt(coupling.truthLog, coupling.plantTimeUs(sentFrames[first + i].timeUs));
    if (!t) return;
    const e = poseError({ x: r[1], y: r[2], theta: r[3] }, t);
    maxPositionM = Math.max(maxPositionM, e.positionM);
    maxHeadingRad = Math.max(maxHeadingRad, e.headingRad);
  });
}
const truth = coupling.truth();
const turnedRad = Math.max(...coupling.truthLog.map((t) => Math.abs(t.theta)));
console.log(`truth: path ${truth.pathM.toFixed(3)} m, turned up to ${turnedRad.toFixed(3)} rad, end pose ` +
            `(${truth.x.toFixed(4)}, ${truth.y.toFixed(4)}, ${truth.theta.toFixed(4)}); ODOMETRY on LCM at most ` +
            `${(1000 * maxPositionM).toFixed(2)} mm and ${maxHeadingRad.toFixed(4)} rad from the truth`);
// Nominally 1.0 m and 1.6 rad less the wheels' lag; a host starved on a loaded machine may let
// the 0.5 s watchdog cut in, so only "it drove and turned" is asserted.
console.log(`command timeouts at the firmware: ${status.commandTimeouts}`);
check(truth.pathM > 0.5 && turnedRad > 0.8, 'the robot drove and turned');
check(contiguous && maxPositionM < 0.005 && maxHeadingRad < 0.01, 'ODOMETRY on LCM agrees with the truth (5 mm, 0.01 rad)');
check(bridgeEnd.code === 0, `mbot_bridge exits 0 on SIGTERM (${JSON.stringify(bridgeEnd)})`);
printLoopTiming('full_stack', status);
speed.add(rig.timeS);
speed.print();
rig.close();
finish('pil_full_stack');
