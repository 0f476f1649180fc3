// Command line of every scenario: node run.mjs SCENARIO --uf2 FILE [--plant FILE] [--sil FILE]
// [--pty FILE] [--bridge FILE] [--drive-host FILE] [--patch FILE] [--seed N]
// [--noise realistic|ideal] [--link usb|uart] (the host link of the bench, lib/bench.mjs). ctest
// passes the built files (../CMakeLists.txt).
import { parseArgs } from 'node:util';

export function scenarioArgs() {
  const { values } = parseArgs({
    options: {
      uf2: { type: 'string' },
      plant: { type: 'string' },
      sil: { type: 'string' },
      pty: { type: 'string' },
      bridge: { type: 'string' },
      'drive-host': { type: 'string' },
      patch: { type: 'string' },
      seed: { type: 'string', default: '1' },
      noise: { type: 'string', default: 'realistic' },
      link: { type: 'string', default: 'usb' },
    },
  });
  if (!values.uf2) throw new Error('--uf2 path/to/mbot_firmware.uf2 is required');
  return {
    uf2: values.uf2, plant: values.plant, sil: values.sil, pty: values.pty, bridge: values.bridge,
    driveHost: values['drive-host'], patch: values.patch, seed: Number(values.seed),
    noise: values.noise, link: values.link,
  };
}

/** The value of a file option a scenario cannot run without. */
export function required(args, name) {
  if (!args[name]) throw new Error(`this scenario needs --${name.replace(/[A-Z]/g, (c) => `-${c.toLowerCase()}`)} FILE`);
  return args[name];
}
