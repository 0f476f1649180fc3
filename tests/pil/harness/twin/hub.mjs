// The LCM hub of `botlab twin`: the full-stack scenario's tcpq hub (../lib/lcm_hub.mjs), bound
// to 127.0.0.1 on an ephemeral port, as a process of its own so that forwarding the robot's
// traffic takes no time from the emulated board. Prints `lcm tcpq://127.0.0.1:PORT` once it
// listens; stops when its standard input ends (or on SIGTERM), printing
// `done published=N errors=M` and the messages per channel.
import { LcmTcpHub } from '../lib/lcm_hub.mjs';

const hub = await LcmTcpHub.start();
console.log(`lcm ${hub.url}`);

let stopped = false;
function stop() {
  if (stopped) return;
  stopped = true;
  let total = 0;
  for (const n of hub.published.values()) total += n;
  console.log(`channels ${[...hub.published].map(([c, n]) => `${c}=${n}`).join(' ')}`);
  console.log(`done published=${total} errors=${hub.errors.length}`);
  hub.close();
  process.exit(0);
}
process.stdin.on('end', stop);
process.stdin.resume();
process.on('SIGTERM', stop);
process.on('SIGINT', stop);
