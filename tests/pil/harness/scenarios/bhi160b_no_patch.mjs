// PIL scenario "bhi160b_no_patch": the image as built without -DMBOT_BHI160B_PATCH (the default
// mbot_firmware.uf2) on a board with the BHI160B model (given the made-up patch, which the
// firmware does not have). Asserts: the firmware found the chip but never reset it or uploaded
// anything; status BHI160B "no patch in this build"; the console says so; no IMU frames and no
// IMU errors; LED 6 blinks per 2 s; the 100 Hz loop runs. No plant: the wheels stand still.
import { readFileSync } from 'node:fs';

import { MbotBench, PINS } from '../lib/bench.mjs';
import { check, finish } from '../lib/check.mjs';
import { required, scenarioArgs } from '../lib/cli.mjs';
import { TOPIC, decodeStatus } from '../lib/frames.mjs';
import { SpeedReport } from '../lib/report.mjs';

const args = scenarioArgs();
const speed = new SpeedReport('bhi160b_no_patch');
const bench = new MbotBench(readFileSync(args.uf2), { bhi160b: new Uint8Array(readFileSync(required(args, 'patch'))) });
const bhi = bench.imu;
bench.run(1.9);
let rises = 0;
let last = bench.mcu.gpio[PINS.LED].outputValue;
const stop = bench.mcu.gpio[PINS.LED].addListener(() => {
  const level = bench.mcu.gpio[PINS.LED].outputValue;
  if (level && !last) rises++;
  last = level;
});
bench.run(2.0);
stop();

check(bhi.resets === 0 && bhi.received.length === 0 && bhi.cpuRunRequests === 0,
      `nothing uploaded (resets ${bhi.resets}, ${bhi.received.length} bytes, ${bhi.cpuRunRequests} run requests)`);
const statuses = bench.framesOf(TOPIC.STATUS).map((f) => decodeStatus(f.payload));
const s = statuses[statuses.length - 1];
check(s?.imuKind === 'BHI160B' && s?.imuLoad === 'no patch in this build',
      `status: BHI160B, no patch in this build (got ${s?.imuKind}, ${s?.imuLoad})`);
check(bench.consoleText.includes('fault: imu not loaded: BHI160B, no patch in this build'),
      'the console names the fault');
check(bench.framesOf(TOPIC.IMU).length === 0 && s?.imuErrors === 0, 'no IMU frames, no IMU errors');
check(rises === 6, `LED: 6 blinks per 2 s (got ${rises})`);
const odometry = bench.framesOf(TOPIC.ODOMETRY).length;
check(odometry >= 380 && odometry <= 391, `100 Hz loop: ${odometry} odometry frames in 3.9 s`);
speed.add(bench.timeUs / 1e6);
speed.print();
finish('pil_bhi160b_no_patch');
