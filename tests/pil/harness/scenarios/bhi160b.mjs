// PIL scenario "bhi160b": the firmware image with a made-up BHI160B patch (mbot-bhi160b-patch
// make-test: valid header, CRC over seeded content, never Bosch's file) on a board whose IMU is
// the BHI160B model (lib/devices.mjs) given that same image, coupled to the ideal plant.
// Asserts: the model received exactly the patch payload (words reversed on the bus), its
// upload CRC matched the header, the CPU was started once; accelerometer and gyroscope were
// configured at 100 Hz, +-4 g and +-500 deg/s; the status and the console say BHI160B in use, no
// IMU errors;
// while the robot drives and turns (up to 1.5 rad/s) every IMU frame's gyro z is, within half an
// LSB of the gyro (500 deg/s / 32768), the mean of the plant's rates in the FIFO transfer the
// firmware read in that loop (or in the last loop that had one), and its accel z is the plant's
// within half an accelerometer LSB; odometry (gyrodometry on) follows the truth; WCET reported.
import { readFileSync } from 'node:fs';

import { calibRecord } from '../lib/calib.mjs';
import { check, finish } from '../lib/check.mjs';
import { required, scenarioArgs } from '../lib/cli.mjs';
import { TOPIC, decodeImu, decodeOdometry, decodeStatus } from '../lib/frames.mjs';
import { SpeedReport, printLoopTiming } from '../lib/report.mjs';
import { Rig } from '../lib/rig.mjs';
import { poseError, truthAt } from '../lib/truth.mjs';

const SCRIPT = [[0.25, 0, 1.5], [0, 1.5, 1.5], [0.2, -1.0, 1.0], [0, 0, 0.5]];
const GYRO_LSB_RADPS = (500 * Math.PI) / 180 / 32768;
const ACCEL_LSB_MPS2 = (4 * 9.80665) / 32768;

const args = scenarioArgs();
const patch = new Uint8Array(readFileSync(required(args, 'patch')));
const speed = new SpeedReport('bhi160b');
const rig = new Rig({ ...args, noise: 'ideal' },
                    { fram: (plant) => calibRecord(plant.fits), truthPeriodUs: 10000, bhi160b: patch });
const { bench, coupling } = rig;
const bhi = bench.imu;
bench.run(0.1);

const payload = patch.subarray(16);
check(bhi.resets === 1, `one reset request before the upload (got ${bhi.resets})`);
check(bhi.received.length === payload.length &&
      bhi.received.every((b, i) => b === payload[(i & ~3) + 3 - (i & 3)]),
      `the model received the ${payload.length}-byte payload, every word reversed (got ${bhi.received.length} bytes)`);
check(bhi.uploadCrc() === bhi.headerCrc(), 'upload CRC equals the header CRC');
check(bhi.cpuRunRequests === 1 && bhi.state === 'running', `CPU started once (${bhi.cpuRunRequests}, ${bhi.state}, ${bhi.refused})`);
const gyroCfg = bhi.sensors.get(4);
const accelCfg = bhi.sensors.get(1);
check(gyroCfg?.rateHz === 100 && gyroCfg?.range === 500, `gyro 100 Hz, 500 deg/s (got ${JSON.stringify(gyroCfg)})`);
check(accelCfg?.rateHz === 100 && accelCfg?.range === 4, `accelerometer 100 Hz, 4 g (got ${JSON.stringify(accelCfg)})`);
const bootStatus = bench.framesOf(TOPIC.STATUS).map((f) => decodeStatus(f.payload))[0];
check(bootStatus?.imuKind === 'BHI160B' && bootStatus?.imuLoad === 'in use',
      `boot status: BHI160B in use (got ${bootStatus?.imuKind}, ${bootStatus?.imuLoad})`);
check(bench.consoleText.includes('imu: present (BHI160B, patch loaded)'),
      'the console (USB interface 0) says the BHI160B is in use');
const bootUs = bench.frames[0]?.timeUs ?? 0;
console.log(`boot: first frame at ${(bootUs / 1000).toFixed(1)} ms emulated (upload of ${patch.length} bytes included)`);

for (const [v, w, seconds] of SCRIPT) rig.drive(v, w, seconds);

// Every IMU frame against the plant rates of the transfer its loop read.
const transfers = bhi.transfers;
let compared = 0;
let worstGyroLsb = 0;
let worstAccelLsb = 0;
let maxAbsGz = 0;
let expected = null;
let ti = 0;
let repeated = 0;
for (const frame of bench.framesOf(TOPIC.IMU)) {
  let fresh = false;
  while (ti < transfers.length && transfers[ti].timeUs <= frame.timeUs) {
    const t = transfers[ti++];
    if (t.gyro.length > 0) {
      expected = t.gyro.reduce((a, g) => a + g.radps[2], 0) / t.gyro.length;
      fresh = true;
    }
  }
  if (expected === null) continue;
  if (!fresh) repeated++;
  const imu = decodeImu(frame.payload);
  worstGyroLsb = Math.max(worstGyroLsb, Math.abs(imu.gyroRadps[2] - expected) / GYRO_LSB_RADPS);
  worstAccelLsb = Math.max(worstAccelLsb, Math.abs(imu.accelMps2[2] - 9.80665) / ACCEL_LSB_MPS2);
  maxAbsGz = Math.max(maxAbsGz, Math.abs(imu.gyroRadps[2]));
  compared++;
}
const imuFrames = bench.framesOf(TOPIC.IMU).length;
console.log(`imu: ${compared} of ${imuFrames} frames compared (${repeated} repeat the previous sample), ` +
            `${bhi.latched} samples latched in ${transfers.length} transfers; worst gyro z error ` +
            `${worstGyroLsb.toFixed(3)} LSB, accel z ${worstAccelLsb.toFixed(3)} LSB, max |gz| ${maxAbsGz.toFixed(3)} rad/s`);
check(compared > 0.95 * imuFrames && compared >= 400, `IMU frames compared: ${compared} of ${imuFrames}`);
check(maxAbsGz > 1.3, `the drive turns at up to 1.5 rad/s (max |gz| ${maxAbsGz.toFixed(3)})`);
check(worstGyroLsb <= 0.5 + 1e-3, `gyro z within half an LSB of the plant (worst ${worstGyroLsb.toFixed(3)} LSB)`);
check(worstAccelLsb <= 0.5 + 1e-2, `accel z within half an LSB of g (worst ${worstAccelLsb.toFixed(3)} LSB)`);

let maxPositionM = 0;
let maxHeadingRad = 0;
for (const frame of bench.framesOf(TOPIC.ODOMETRY)) {
  const odometry = decodeOdometry(frame.payload);
  const truth = truthAt(coupling.truthLog, coupling.plantTimeUs(Number(odometry.utimeUs)));
  if (!truth) continue;
  const e = poseError(odometry, truth);
  maxPositionM = Math.max(maxPositionM, e.positionM);
  maxHeadingRad = Math.max(maxHeadingRad, e.headingRad);
}
console.log(`odometry: max ${(1000 * maxPositionM).toFixed(2)} mm, ${(1000 * maxHeadingRad).toFixed(2)} mrad`);
check(maxPositionM < 0.002 && maxHeadingRad < 0.005, 'odometry within 2 mm / 5 mrad of the truth');

const statuses = bench.framesOf(TOPIC.STATUS).map((f) => decodeStatus(f.payload));
const last = statuses[statuses.length - 1];
printLoopTiming('bhi160b', last);
check(last.imuErrors === 0, `no IMU errors (got ${last.imuErrors})`);
check(last.loopOverruns === 0 && last.execTimeMaxUs < last.loopPeriodUs, 'no overruns, WCET below the period');
speed.add(bench.timeUs / 1e6);
speed.print();
rig.close();
finish('pil_bhi160b');
