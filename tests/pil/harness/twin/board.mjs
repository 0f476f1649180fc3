// The board of `botlab twin`: the firmware UF2 in rp2040js coupled to the simulator's robot (the
// PIL plant, ../lib/rig.mjs, here in a world: its walls stop the robot), its USB data function on
// a pseudo-terminal (mbot-pil-pty, ../lib/pty_link.mjs) for mbot_bridge to open as the board.
// As in pil_full_stack, the emulator is paced to the wall clock (2 ms slices, sleeping while
// ahead), because the robot's programs live on wall time. On a loaded machine it falls behind;
// it then catches up at full speed only within MAX_BEHIND_MS and beyond that slips (the pacing
// origin moves on): the robot's world runs slower for a moment instead of replaying seconds of
// motion in a burst that the wall-time programs would see as a robot moving several times too
// fast. The slipped time is reported (`slipped_s`); emulated / wall time is the real-time factor.
//
//   node board.mjs --uf2 F --plant F --pty F --world W.map [--start x,y,theta] [--seed 1]
//                  [--noise realistic|ideal] [--truth-period-ms 10]
// Standard output, for botlab twin:
//   board /dev/pts/N                          once, when the board's data port is ready
//   truth <wall_us> <plant_us> <x> <y> <theta>  the plant's true pose (world frame) every truth
//                                             period; wall_us is the host clock (Unix epoch) at
//                                             which the emulation reached that instant
//   speed <emulated_s> <wall_s> <slipped_s>   once a wall second, since the start
//   done <key=value ...>                      at the end (emulated_s, wall_s, max_lag_ms, slipped_s,
//                                             velocity_frames, command_timeouts, time_synced, path_m)
// Stops when its standard input ends (or on SIGTERM). The board's FRAM holds the calibration of
// the plant's motors (a calibrated robot), as in pil_full_stack.
import { parseArgs } from 'node:util';
import { setTimeout as sleep } from 'node:timers/promises';

import { calibRecord } from '../lib/calib.mjs';
import { FrameParser, TOPIC, decodeStatus } from '../lib/frames.mjs';
import { PtyLink } from '../lib/pty_link.mjs';
import { Rig } from '../lib/rig.mjs';

const SLICE_S = 0.002;
const MAX_BEHIND_MS = 50;
const { values: opt } = parseArgs({
  options: {
    uf2: { type: 'string' }, plant: { type: 'string' }, pty: { type: 'string' }, world: { type: 'string' },
    start: { type: 'string', default: '0,0,0' }, seed: { type: 'string', default: '1' },
    noise: { type: 'string', default: 'realistic' }, 'truth-period-ms': { type: 'string', default: '10' },
  },
});
for (const name of ['uf2', 'plant', 'pty', 'world']) {
  if (!opt[name]) {
    console.error(`board.mjs: --${name} is required`);
    process.exit(2);
  }
}
const truthPeriodUs = Math.round(Number(opt['truth-period-ms']) * 1000);
const wallUs = () => Math.round((performance.timeOrigin + performance.now()) * 1000);

const link = await PtyLink.start(opt.pty);
const rig = new Rig({ uf2: opt.uf2, plant: opt.plant, seed: Number(opt.seed), noise: opt.noise },
  { fram: (plant) => calibRecord(plant.fits), truthPeriodUs, plantArgs: ['--world', opt.world, '--start', opt.start] });
const { bench, coupling } = rig;
console.log(`board ${link.device}`);

let stopping = false;
process.stdin.on('end', () => { stopping = true; });
process.stdin.resume();
process.on('SIGTERM', () => { stopping = true; });

const toFirmware = new FrameParser();
let velocityFrames = 0;
let lastStatus = null;
let out = [];
const wallStartMs = performance.now();
let nextSpeedMs = wallStartMs + 1000;
let maxLagMs = 0;
let slippedMs = 0;
while (!stopping) {
  bench.run(SLICE_S);
  // The firmware's bytes go to the pty; its frames are kept only as the last status (long runs).
  link.write(bench.rxBytes);
  bench.rxBytes.length = 0;
  for (const f of bench.frames) if (f.topic === TOPIC.STATUS) lastStatus = f;
  bench.frames.length = 0;
  const fromHost = link.take();
  if (fromHost.length > 0) {
    bench.sendBytes(fromHost);
    for (const f of toFirmware.push(fromHost)) if (f.topic === TOPIC.VELOCITY_CMD) velocityFrames++;
  }
  // Truth samples, stamped with the host time at which the emulation got there.
  const now = wallUs();
  const endPlantUs = coupling.plantTimeUs(bench.timeUs);
  for (const t of coupling.truthLog) {
    out.push(`truth ${now - Math.round(endPlantUs - t.tUs)} ${t.tUs} ${t.x} ${t.y} ${t.theta}\n`);
  }
  coupling.truthLog.length = 0;
  const nowMs = performance.now();
  if (nowMs >= nextSpeedMs) {
    out.push(`speed ${rig.timeS.toFixed(3)} ${((nowMs - wallStartMs) / 1000).toFixed(3)} ${(slippedMs / 1000).toFixed(3)}\n`);
    nextSpeedMs += 1000;
  }
  if (out.length > 0) {
    process.stdout.write(out.join(''));
    out = [];
  }
  let aheadMs = rig.timeS * 1000 - (nowMs - wallStartMs - slippedMs);
  maxLagMs = Math.max(maxLagMs, -aheadMs);
  if (-aheadMs > MAX_BEHIND_MS) {
    slippedMs += -aheadMs - MAX_BEHIND_MS;
    aheadMs = -MAX_BEHIND_MS;
  }
  if (aheadMs > 0) await sleep(aheadMs);
  else await new Promise((resolve) => setImmediate(resolve));
}
const wallS = (performance.now() - wallStartMs) / 1000;
const status = lastStatus ? decodeStatus(lastStatus.payload) : null;
const truth = coupling.truth();
process.stdout.write(`done emulated_s=${rig.timeS.toFixed(3)} wall_s=${wallS.toFixed(3)} ` +
  `max_lag_ms=${maxLagMs.toFixed(1)} slipped_s=${(slippedMs / 1000).toFixed(3)} velocity_frames=${velocityFrames} ` +
  `command_timeouts=${status?.commandTimeouts ?? -1} time_synced=${status?.timeSynced ? 1 : 0} ` +
  `path_m=${truth.pathM.toFixed(3)}\n`);
link.close();
rig.close();
process.exit(0);
