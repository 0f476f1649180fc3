// The plant program (tests/pil/plant, protocol in plant_protocol.hpp) as a child process, driven
// synchronously: every request blocks until its reply, so the emulator and the plant advance in
// lock-step on simulated time and nothing depends on scheduling or wall time.
//
// Node's pipes to a child are non-blocking, so the bench could not wait for a reply inside an
// emulator alarm. The plant's stdin and stdout are therefore two named pipes (FIFOs) in a
// private temporary directory, opened by the harness with ordinary blocking file I/O. A shell
// `exec` opens them in a fixed order (stdin first), the same order the harness opens its ends,
// so neither side can wait for the other. When the plant dies, the next read sees end-of-file and
// throws.
import { execFileSync, spawn } from 'node:child_process';
import { closeSync, mkdtempSync, openSync, readSync, rmSync, writeSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const PROTOCOL_VERSION = '1';

export class PlantProcess {
  /** options: { seed: integer, noise: 'realistic' (botlab-sim's default robot) | 'ideal',
   *  args: more of the plant's options, e.g. ['--world', 'W.map', '--start', 'x,y,theta'] } */
  constructor(plantPath, options = {}) {
    const seed = options.seed ?? 1;
    const noise = options.noise ?? 'realistic';
    this.dir = mkdtempSync(join(tmpdir(), 'mbot-pil-plant-'));
    const toPlant = join(this.dir, 'to_plant');
    const fromPlant = join(this.dir, 'from_plant');
    execFileSync('mkfifo', ['-m', '600', toPlant, fromPlant]);
    this.child = spawn('/bin/sh', ['-c', 'exec "$0" "$@" <"$PIL_TO_PLANT" >"$PIL_FROM_PLANT"',
      plantPath, '--seed', String(seed), '--noise', noise, ...(options.args ?? [])], {
      env: { ...process.env, PIL_TO_PLANT: toPlant, PIL_FROM_PLANT: fromPlant },
      stdio: ['ignore', 'ignore', 'inherit'],
    });
    this.toFd = openSync(toPlant, 'w');
    this.fromFd = openSync(fromPlant, 'r');
    this.readBuf = Buffer.alloc(1 << 16);
    this.pending = '';
    this.killOnExit = () => this.child.kill();
    process.on('exit', this.killOnExit);

    const hello = this.#readLine().split(' ');
    if (hello[0] !== 'mbot-pil-plant' || hello[1] !== PROTOCOL_VERSION) {
      throw new Error(`plant: expected protocol ${PROTOCOL_VERSION}, got "${hello.join(' ')}"`);
    }
    /** The hello line's key=value fields, as text. */
    this.info = Object.fromEntries(hello.slice(2).map((kv) => kv.split('=')));
    const fit = (text) => {
      const [fs, fi, bs, bi] = text.split(',').map(Number);
      return { forward: { slope: fs, interceptMps: fi }, backward: { slope: bs, interceptMps: bi } };
    };
    /** The motor models' true duty -> speed lines, what a calibration should find. */
    this.fits = { left: fit(this.info.left_fit), right: fit(this.info.right_fit) };
  }

  /** Advances dtUs (integer) with M0's and M1's signed pin duties; returns the plant time after
   *  the step and the encoder edges [{offsetNs, encoder, state}] in time order. */
  step(dtUs, m0Duty, m1Duty) {
    const f = this.#request(`step ${dtUs} ${m0Duty} ${m1Duty}`, 'edges');
    const n = Number(f[2]);
    const edges = new Array(n);
    for (let i = 0; i < n; i++) {
      edges[i] = { offsetNs: Number(f[3 + 3 * i]), encoder: Number(f[4 + 3 * i]), state: Number(f[5 + 3 * i]) };
    }
    return { tUs: Number(f[1]), edges };
  }

  /** The IMU sample now [rad/s, m/s^2]; starts the plant's next averaging interval. */
  imu() {
    const v = this.#request('imu', 'imu').slice(1).map(Number);
    return { gyroRadps: v.slice(0, 3), accelMps2: v.slice(3, 6) };
  }

  /** Ground truth now: pose, distance driven, wheel speeds (encoder radius), forward ticks. */
  truth() {
    const v = this.#request('truth', 'truth').slice(1).map(Number);
    return {
      tUs: v[0], x: v[1], y: v[2], theta: v[3], pathM: v[4], leftMps: v[5], rightMps: v[6],
      leftTicks: v[7], rightTicks: v[8],
    };
  }

  close() {
    if (this.toFd === null) return;
    writeSync(this.toFd, 'quit\n');
    closeSync(this.toFd);
    closeSync(this.fromFd);
    this.toFd = null;
    process.off('exit', this.killOnExit);
    rmSync(this.dir, { recursive: true, force: true });
  }

  #request(line, replyKind) {
    writeSync(this.toFd, `${line}\n`);
    const reply = this.#readLine();
    const fields = reply.split(' ');
    if (fields[0] !== replyKind) throw new Error(`plant: "${line}" answered "${reply}"`);
    return fields;
  }

  #readLine() {
    for (;;) {
      const nl = this.pending.indexOf('\n');
      if (nl >= 0) {
        const line = this.pending.slice(0, nl);
        this.pending = this.pending.slice(nl + 1);
        return line;
      }
      const n = readSync(this.fromFd, this.readBuf, 0, this.readBuf.length, null);
      if (n === 0) throw new Error('plant: exited (end of its output)');
      this.pending += this.readBuf.toString('latin1', 0, n);
    }
  }
}
