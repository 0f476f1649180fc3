// A scenario's test rig: the firmware UF2 on the bench, coupled to a plant process, plus the
// host's habit of re-sending a velocity command at a fixed rate.
import { readFileSync } from 'node:fs';

import { MbotBench } from './bench.mjs';
import { required } from './cli.mjs';
import { PlantCoupling } from './coupling.mjs';
import { TOPIC } from './frames.mjs';
import { velocityCmd } from './messages.mjs';
import { PlantProcess } from './plant.mjs';

export class Rig {
  /** options: { seed, noise ('realistic' | 'ideal'), fram: Uint8Array or (plant) => Uint8Array,
   *  truthPeriodUs, imu: false to remove the IMU, bhi160b: patch image for a BHI160B model,
   *  plantArgs: more of the plant's options (its world and start) } */
  constructor(args, options = {}) {
    this.plant = new PlantProcess(required(args, 'plant'), {
      seed: options.seed ?? args.seed, noise: options.noise ?? args.noise, args: options.plantArgs,
    });
    const fram = typeof options.fram === 'function' ? options.fram(this.plant) : options.fram;
    this.bench = new MbotBench(readFileSync(args.uf2), { fram, imu: options.imu, bhi160b: options.bhi160b });
    this.coupling = new PlantCoupling(this.bench, this.plant, { truthPeriodUs: options.truthPeriodUs });
  }

  get timeS() { return this.bench.timeUs / 1e6; }

  /** Sends velocity commands (v [m/s], w [rad/s]) every periodS for seconds, as a host does. */
  drive(vMps, wRadps, seconds, periodS = 0.1) {
    const count = Math.round(seconds / periodS);
    for (let i = 0; i < count; i++) {
      this.bench.sendFrame(TOPIC.VELOCITY_CMD, velocityCmd(vMps, wRadps));
      this.bench.run(periodS);
    }
  }

  close() { this.plant.close(); }
}
