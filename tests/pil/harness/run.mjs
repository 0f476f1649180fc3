// Runs one PIL scenario, or skips it (exit 77, ctest's SKIP_RETURN_CODE) with the reason when
// something it needs is missing: the emulator package (npm ci), the firmware image, or a native
// helper that was not built.
//   node run.mjs SCENARIO --uf2 FILE [--plant FILE ...]      (scenarios/SCENARIO.mjs)
import { existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { parseArgs } from 'node:util';

const SKIP = 77;
const here = dirname(fileURLToPath(import.meta.url));

function skip(reason) {
  console.log(`SKIP: ${reason}`);
  process.exit(SKIP);
}

const scenario = process.argv[2];
const scenarioPath = join(here, 'scenarios', `${scenario}.mjs`);
if (!scenario || !existsSync(scenarioPath)) {
  console.error(`usage: node run.mjs SCENARIO --uf2 FILE [...]; no scenario "${scenario}"`);
  process.exit(2);
}
if (!existsSync(join(here, 'node_modules', 'rp2040js', 'package.json'))) {
  skip(`rp2040js is not installed: run \`npm ci --prefix ${here}\` (scripts/setup.sh does)`);
}
const FILE_OPTIONS = ['uf2', 'plant', 'sil', 'pty', 'bridge', 'drive-host', 'patch'];
const { values } = parseArgs({
  args: process.argv.slice(3),
  strict: false,
  options: Object.fromEntries(FILE_OPTIONS.map((o) => [o, { type: 'string' }])),
});
for (const option of FILE_OPTIONS) {
  const file = values[option];
  if (typeof file === 'string' && !existsSync(file)) skip(`--${option} ${file} does not exist (not built?)`);
}
process.argv.splice(2, 1); // the scenario sees only its options
await import(pathToFileURL(scenarioPath).href);
