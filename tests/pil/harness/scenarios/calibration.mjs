// PIL scenario "calibration": calibration mode end to end on the simulated robot (blank FRAM).
//  1. A calib-run frame (topic 303) starts the sweep: the wheels alternate direction, the robot
//     stays within 1 m of its start (0.6 + 0.5 s at up to 0.8 duty each way), and within 40 s a calib_data reply with the run's
//     request id reports "accepted".
//  2. The fits agree with what the simulator's own calibration finds with the same firmware
//     code and parameters (mbot-pil-sil-drive --calibrate, same models and seed): each slope
//     within 3% and each zero-speed duty (-intercept / slope) within 0.01 of the simulator's
//     (the two runs draw the motor noise differently). Against the motor models' true lines
//     (the plant's hello): zero-speed duty within 0.02 (the firmware's own tolerance,
//     MBOT_CALIB_DEADBAND_TOL_DUTY), slope within 3%: the firmware's sweep (0.6 s settle after
//     each sign change, 0.5 s windows) fits the simulator's motors within ~1%, as the
//     simulator's calibration experiment reports (sim/experiments/calibration_experiment.hpp).
//  3. The FRAM holds the same fits in a valid record; the status says calibration valid/stored.
import { execFileSync } from 'node:child_process';

import { crc32Mpeg2 } from '../lib/bench.mjs';
import { check, finish } from '../lib/check.mjs';
import { required, scenarioArgs } from '../lib/cli.mjs';
import { TOPIC, decodeCalibData, decodeStatus } from '../lib/frames.mjs';
import { calibRequest } from '../lib/messages.mjs';
import { SpeedReport, printLoopTiming } from '../lib/report.mjs';
import { Rig } from '../lib/rig.mjs';

const START_S = 0.05;
const SIL_SLOPE_TOLERANCE = 0.03;
const SIL_ZERO_DUTY_TOLERANCE = 0.01;
const TRUE_SLOPE_TOLERANCE = 0.03;
const TRUE_ZERO_DUTY_TOLERANCE = 0.02;

const args = scenarioArgs();
const silFields = Object.fromEntries(execFileSync(required(args, 'sil'), [
  '--calibrate', '--seed', String(args.seed), '--noise', args.noise, '--start-s', String(START_S),
]).toString().trim().split(' ').slice(1).map((kv) => kv.split('=')));
const silFit = (text) => {
  const [fs, fi, bs, bi] = text.split(',').map(Number);
  return { forward: { slope: fs, interceptMps: fi }, backward: { slope: bs, interceptMps: bi } };
};
const sil = { left: silFit(silFields.left_fit), right: silFit(silFields.right_fit) };
check(silFields.state === 'done', `the simulator's calibration finishes (${silFields.state})`);

const speed = new SpeedReport('calibration');
const rig = new Rig(args, { truthPeriodUs: 20000 });
const { bench, coupling, plant } = rig;
bench.run(START_S);
bench.sendFrame(TOPIC.CALIB_RUN, calibRequest(77));

let sawForward = false;
let sawBackward = false;
let reply = null;
for (let i = 0; i < 4000 && reply === null; i++) {
  bench.run(0.01);
  const d = bench.wheelDuty();
  if (d.left > 0 && d.right > 0) sawForward = true;
  if (d.left < 0 && d.right < 0) sawBackward = true;
  const data = bench.framesOf(TOPIC.CALIB_DATA).map((f) => decodeCalibData(f.payload));
  reply = data.find((c) => c.requestId === 77) ?? null;
}
const farthestM = Math.max(...coupling.truthLog.map((t) => Math.hypot(t.x, t.y)));
console.log(`sweep took ${(rig.timeS - START_S).toFixed(2)} s; the robot stayed within ${farthestM.toFixed(3)} m of its start`);
check(sawForward && sawBackward, 'the sweep drives both wheels forward and backward');
check(reply !== null && reply.writeResult === 'accepted', `calibration accepted (${JSON.stringify(reply)})`);
check(farthestM < 1.0, 'the robot stays within 1 m of its start');
if (reply) {
  const zero = (fit) => -fit.interceptMps / fit.slope;
  const pct = (x) => `${x >= 0 ? '+' : ''}${(100 * x).toFixed(2)}%`;
  for (const wheel of ['left', 'right']) {
    for (const dir of ['forward', 'backward']) {
      const got = reply[wheel][dir];
      const ref = sil[wheel][dir];
      const truth = plant.fits[wheel][dir];
      const silSlope = got.slope / ref.slope - 1;
      const silZero = zero(got) - zero(ref);
      const trueSlope = got.slope / truth.slope - 1;
      const trueZero = zero(got) - zero(truth);
      console.log(`${wheel} ${dir}: slope ${got.slope.toFixed(4)} (simulator ${ref.slope.toFixed(4)}, ` +
                  `${pct(silSlope)}; true ${truth.slope.toFixed(4)}, ${pct(trueSlope)}), zero-speed duty ` +
                  `${zero(got).toFixed(4)} (simulator ${zero(ref).toFixed(4)}, true ${zero(truth).toFixed(4)})`);
      check(Math.abs(silSlope) < SIL_SLOPE_TOLERANCE, `${wheel} ${dir}: slope within 3% of the simulator's calibration`);
      check(Math.abs(silZero) < SIL_ZERO_DUTY_TOLERANCE, `${wheel} ${dir}: zero-speed duty within 0.01 of the simulator's`);
      check(Math.abs(trueSlope) < TRUE_SLOPE_TOLERANCE, `${wheel} ${dir}: slope within 3% of the true one`);
      check(Math.abs(trueZero) < TRUE_ZERO_DUTY_TOLERANCE, `${wheel} ${dir}: zero-speed duty within 0.02 of the true one`);
    }
  }
  check(reply.source === 'stored' && reply.validMask === 0x0f, 'fits stored and all valid');
  const mem = bench.fram.mem;
  const v = new DataView(mem.buffer);
  check(crc32Mpeg2(mem.slice(0, 40)) === v.getUint32(40, true), 'FRAM record CRC valid');
  check(Math.abs(v.getFloat32(24, true) - reply.right.forward.slope) < 1e-6, 'FRAM holds the reported fit');
}
bench.run(1.0);
const status = decodeStatus(bench.framesOf(TOPIC.STATUS).at(-1).payload);
check(status.calibValid && status.calibSource === 'stored', 'status: calibration valid and stored');
printLoopTiming('calibration', status);
speed.add(rig.timeS);
speed.print();
rig.close();
finish('pil_calibration');
