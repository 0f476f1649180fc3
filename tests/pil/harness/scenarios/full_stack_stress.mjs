// PIL scenario "full_stack_stress": the full_stack scenario, unchanged, with a CPU hog beside it:
// one busy-looping process per CPU at normal priority for the whole run, as a loaded laptop has
// (the robot's programs are then starved at times, and the drive host publishes its backlog in
// bursts and exits right after the last one: the case in which its last commands used to be
// lost, see full_stack.mjs, check 1). The hogs stop when this process exits, however it exits;
// each also stops itself after HOG_LIMIT_S.
import { spawn } from 'node:child_process';
import { availableParallelism } from 'node:os';

const HOG_LIMIT_S = 300;
const hogs = [];
for (let i = 0; i < availableParallelism(); i++) {
  hogs.push(spawn(process.execPath, ['-e', `const end = Date.now() + ${HOG_LIMIT_S * 1000}; while (Date.now() < end) {}`],
    { stdio: 'ignore' }));
}
process.on('exit', () => { for (const hog of hogs) hog.kill('SIGKILL'); });
console.log(`stress: ${hogs.length} CPU hogs (busy loops) running beside the scenario`);
await import('./full_stack.mjs');
