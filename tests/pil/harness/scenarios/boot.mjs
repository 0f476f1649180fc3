// PIL scenario "boot": the UF2 as flashed, blank FRAM, IMU present. Within the first 1.2 s of
// simulated time the firmware must send, as frames: the boot banner (firmware and protocol
// version), the calibration in use (defaults, since the FRAM is blank) and a status saying the
// calibration is not valid; keep both motors at duty 0; run its 100 Hz loop (odometry and
// encoder messages, a second status with the measured loop WCET); and blink the LED. A second
// run must produce the same bytes at the same simulated times.
// No plant: the wheels stand still (encoder pins low) and the IMU model holds its rest sample.
import { readFileSync } from 'node:fs';

import { MbotBench } from '../lib/bench.mjs';
import { check, finish } from '../lib/check.mjs';
import { scenarioArgs } from '../lib/cli.mjs';
import { TOPIC, decodeBanner, decodeCalibData, decodeStatus } from '../lib/frames.mjs';
import { SpeedReport, printLoopTiming } from '../lib/report.mjs';

const { uf2: uf2Path, link } = scenarioArgs();
const speed = new SpeedReport(`boot (${link})`);
const bench = new MbotBench(readFileSync(uf2Path), { link });
bench.run(0.05);
const first = bench.frames.slice(0, 3).map((f) => f.topic);
check(JSON.stringify(first) === JSON.stringify([TOPIC.BOOT_BANNER, TOPIC.CALIB_DATA, TOPIC.STATUS]),
      `first frames are banner, calib data, status (got ${first})`);

const banners = bench.framesOf(TOPIC.BOOT_BANNER);
check(banners.length === 1, `exactly one banner (got ${banners.length})`);
if (banners.length > 0) {
  const b = decodeBanner(banners[0].payload);
  console.log(`banner: "${b.text}" firmware ${b.major}.${b.minor}.${b.patch} protocol ${b.protocolVersion}`);
  check(b.text.startsWith('mbot-botlab'), 'banner text names the firmware');
  check(b.protocolVersion === 2, 'protocol version 2');
}
const calib = bench.framesOf(TOPIC.CALIB_DATA);
if (calib.length > 0) {
  const c = decodeCalibData(calib[0].payload);
  check(c.source === 'defaults' && c.requestId === 0 && c.writeResult === 'none',
        `blank FRAM: unsolicited calib data from defaults (got ${JSON.stringify(c)})`);
}
const bootStatus = bench.framesOf(TOPIC.STATUS)[0];
if (bootStatus) {
  const s = decodeStatus(bootStatus.payload);
  check(!s.calibValid && s.calibSource === 'defaults', 'status: calibration not valid (blank FRAM)');
  check(s.loopPeriodUs === 10000, `status: 10 ms loop period (got ${s.loopPeriodUs})`);
  check(s.imuKind === 'ICM-20948' && s.imuLoad === 'in use',
        `status: the ICM-20948 found and in use (got ${s.imuKind}, ${s.imuLoad})`);
}

let dutyAlwaysZero = true;
for (let i = 0; i < 115; i++) {
  bench.run(0.01);
  const d = bench.motorDuty();
  if (d.left !== 0 || d.right !== 0) dutyAlwaysZero = false;
}
check(dutyAlwaysZero, 'motors stay at duty 0 without a command');
const odometry = bench.framesOf(TOPIC.ODOMETRY).length;
check(odometry >= 110 && odometry <= 121, `about 100 odometry messages per second (got ${odometry} in 1.2 s)`);
check(bench.framesOf(TOPIC.ENCODERS).length === odometry, 'one encoders message per loop');
check(bench.framesOf(TOPIC.IMU).length === odometry, 'one IMU message per loop');
const statuses = bench.framesOf(TOPIC.STATUS);
check(statuses.length === 2, `status at boot and after 1 s (got ${statuses.length})`);
if (statuses.length === 2) {
  const s = decodeStatus(statuses[1].payload);
  printLoopTiming('boot', s);
  check(s.execTimeMaxCycles > 0 && s.execTimeMaxUs < s.loopPeriodUs, 'WCET measured and below the period');
  check(s.loopOverruns === 0, 'no loop overruns');
  check(s.loopPeriodMaxUs <= 10100, `loop interval at most 10.1 ms (got ${s.loopPeriodMaxUs})`);
}
check(bench.ledEdges >= 2, `LED blinks (${bench.ledEdges} edges)`);
check(bench.parser.skipped === 0, `every byte from the firmware is inside a frame (skipped ${bench.parser.skipped})`);
// Determinism: a second run of the same image produces the same bytes at the same times.
if (link === 'usb') {
  console.log(`console (interface 0):\n  ${bench.consoleText.trim().split('\r\n').join('\n  ')}`);
  check(bench.consoleText.includes('mbot-botlab 0.1.0') && bench.consoleText.includes('firmware 0.1.0, protocol 2') &&
        bench.consoleText.includes('calibration: not valid (blank'), 'the console prints banner, version and calibration state');
  check(bench.uartBytes > 0, 'UART0 carries the frames too');
}
const again = new MbotBench(readFileSync(uf2Path), { link });
again.run(1.2);
const same = again.frames.length === bench.frames.length &&
  again.frames.every((f, i) => f.timeUs === bench.frames[i].timeUs &&
                               Buffer.compare(Buffer.from(f.payload), Buffer.from(bench.frames[i].payload)) === 0);
check(same && Buffer.compare(Buffer.from(again.rxBytes), Buffer.from(bench.rxBytes)) === 0,
      'a second run is byte- and time-identical');
speed.add(bench.timeUs / 1e6 + again.timeUs / 1e6);
speed.print();
finish(`pil_boot (${link})`);
