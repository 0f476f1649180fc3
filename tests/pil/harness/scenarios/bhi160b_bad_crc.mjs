// PIL scenario "bhi160b_bad_crc": the firmware image whose made-up BHI160B patch has a wrong
// header CRC (mbot-bhi160b-patch make-test --bad-crc), on a board with the BHI160B model given
// that image. Asserts: the whole payload was uploaded, the model's upload CRC differs from the
// header's, the firmware never asked the chip to run it (and the model refuses a run of an image
// with a wrong CRC); status and console: BHI160B, "upload CRC mismatch"; no IMU frames, no IMU
// errors;
// the LED blinks 6 times per 2 s; and motors and odometry still work: a 0.3 m/s drive moves the
// robot and odometry follows the truth.
import { readFileSync } from 'node:fs';

import { calibRecord } from '../lib/calib.mjs';
import { check, finish } from '../lib/check.mjs';
import { required, scenarioArgs } from '../lib/cli.mjs';
import { TOPIC, decodeOdometry, decodeStatus } from '../lib/frames.mjs';
import { PINS } from '../lib/bench.mjs';
import { SpeedReport, printLoopTiming } from '../lib/report.mjs';
import { Rig } from '../lib/rig.mjs';
import { poseError, truthAt } from '../lib/truth.mjs';

const args = scenarioArgs();
const patch = new Uint8Array(readFileSync(required(args, 'patch')));
const speed = new SpeedReport('bhi160b_bad_crc');
const rig = new Rig({ ...args, noise: 'ideal' },
                    { fram: (plant) => calibRecord(plant.fits), truthPeriodUs: 10000, bhi160b: patch });
const { bench, coupling } = rig;
const bhi = bench.imu;
bench.run(0.1);

check(bhi.received.length === patch.length - 16, `the payload was uploaded (${bhi.received.length} bytes)`);
check(bhi.uploadCrc() !== bhi.headerCrc(),
      `upload CRC 0x${bhi.uploadCrc().toString(16)} differs from the header's 0x${bhi.headerCrc().toString(16)}`);
check(bhi.cpuRunRequests === 0 && bhi.state !== 'running', `the CPU was never started (${bhi.cpuRunRequests}, ${bhi.state})`);
check(bench.consoleText.includes('fault: imu not loaded: BHI160B, upload CRC mismatch'),
      'the console (USB interface 0) names the fault');
// The model's own refusal: a run request for this image is refused.
const probe = new (bhi.constructor)(patch);
probe.store(0x9b, 1);
probe.store(0x34, 2);
for (let i = 0; i < payload(patch).length; i++) probe.received.push(payload(patch)[(i & ~3) + 3 - (i & 3)]);
probe.store(0x34, 1);
check(probe.state === 'halted' && probe.refused === 'the patch header CRC is wrong',
      `the model refuses to run it (${probe.state}: ${probe.refused})`);

// The LED over one 2 s period: rising edges.
let rises = 0;
let lastLevel = false;
const ledListener = () => {
  const level = bench.mcu.gpio[PINS.LED].outputValue;
  if (level && !lastLevel) rises++;
  lastLevel = level;
};
bench.run(1.8); // to 0.1 s before the next 2 s LED period (6 blinks take its first 1.8 s)
lastLevel = bench.mcu.gpio[PINS.LED].outputValue;
const stopListening = bench.mcu.gpio[PINS.LED].addListener(ledListener);
bench.run(2.0);
stopListening();
check(rises === 6, `LED: 6 blinks per 2 s, IMU not loaded (got ${rises})`);

const start = coupling.truth();
rig.drive(0.3, 0, 2.0);
rig.drive(0, 0, 0.5);
const end = coupling.truth();
const driven = Math.hypot(end.x - start.x, end.y - start.y);
check(driven > 0.5, `the robot drove (${driven.toFixed(3)} m in 2 s at 0.3 m/s)`);
let maxPositionM = 0;
let compared = 0;
for (const frame of bench.framesOf(TOPIC.ODOMETRY)) {
  const odometry = decodeOdometry(frame.payload);
  const truth = truthAt(coupling.truthLog, coupling.plantTimeUs(Number(odometry.utimeUs)));
  if (!truth) continue;
  maxPositionM = Math.max(maxPositionM, poseError(odometry, truth).positionM);
  compared++;
}
console.log(`drove ${driven.toFixed(3)} m; odometry max error ${(1000 * maxPositionM).toFixed(2)} mm over ${compared} frames`);
check(compared > 500 && maxPositionM < 0.002, 'odometry within 2 mm of the truth');
check(bench.framesOf(TOPIC.IMU).length === 0, 'no IMU frames');
const statuses = bench.framesOf(TOPIC.STATUS).map((f) => decodeStatus(f.payload));
const last = statuses[statuses.length - 1];
check(last.imuKind === 'BHI160B' && last.imuLoad === 'upload CRC mismatch',
      `status: BHI160B, upload CRC mismatch (got ${last.imuKind}, ${last.imuLoad})`);
printLoopTiming('bhi160b_bad_crc', last);
check(last.imuErrors === 0 && last.loopOverruns === 0, 'no IMU errors, no overruns');
speed.add(bench.timeUs / 1e6);
speed.print();
rig.close();
finish('pil_bhi160b_bad_crc');

function payload(image) { return image.subarray(16); }
