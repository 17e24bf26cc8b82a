// Test helpers: run the swarmplan CLI, parse the test scripts' arguments.
import { spawnSync } from 'node:child_process';

/// Runs `cli args...`; returns {status, output} (stdout and stderr together).
export function runCli(cli, args) {
  const r = spawnSync(cli, args, { encoding: 'utf8', maxBuffer: 64 << 20 });
  if (r.error) throw r.error;
  return { status: r.status, output: `${r.stdout}${r.stderr}` };
}

/// --key value pairs into an object (a key without a value is true).
export function parseArgs(argv) {
  const out = {};
  for (let i = 0; i < argv.length; ++i) {
    if (!argv[i].startsWith('--')) throw new Error(`unexpected argument ${argv[i]}`);
    const key = argv[i].slice(2);
    out[key] = i + 1 < argv.length && !argv[i + 1].startsWith('--') ? argv[++i] : true;
  }
  return out;
}

let failures = 0;
export function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) ++failures;
}
export const failed = () => failures;

/// A small run of its own: launch3 (3 drones crossing) in the simulator, 8 s.
export function makeRun(cli, source, dir) {
  const r = runCli(cli, ['sim', `${source}/configs/scenarios/launch3.yaml`, '--mode', 'cdd', '--delay-ms', '100',
    '--time-limit-s', '8', '--quiet', '--out', dir]);
  if (r.status !== 0) throw new Error(`swarmplan sim failed (${r.status}): ${r.output}`);
  return dir;
}
