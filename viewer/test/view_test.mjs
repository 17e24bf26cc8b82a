// Test of `swarmplan view`: the page of a fresh run loads in headless Chromium without a console
// error or a network request, holds one drone object per drone, and moves between t = 0 and 5 s;
// clicking a drone shows its counters; bad run directories exit 2 naming the file.
//   node view_test.mjs --cli build/swarmplan --work DIR [--run RUN_DIR] [--screenshot OUT.png --at T]
import { chromium } from 'playwright-core';
import { cpSync, existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync, mkdirSync, unlinkSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { tmpdir } from 'node:os';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { check, failed, makeRun, parseArgs, runCli } from './run_cli.mjs';

const args = parseArgs(process.argv.slice(2));
const source = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const cli = resolve(args.cli || `${source}/build/swarmplan`);
const work = resolve(args.work || mkdtempSync(join(tmpdir(), 'swarmplan-view-')));
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const chromiumPath = process.env.SWARMPLAN_CHROMIUM || '/usr/bin/chromium';

// --- the command ---
const run = args.run ? resolve(args.run) : makeRun(cli, source, join(work, 'run'));
const page = join(work, 'view.html');
let r = runCli(cli, ['view', run, '--out', page]);
check(r.status === 0 && existsSync(page), `swarmplan view writes the page (${r.output.trim()})`);
const html = readFileSync(page, 'utf8');
check(!/(src|href)\s*=\s*["']?(https?:)?\/\//i.test(html) && !/<link\b/i.test(html), 'the page references nothing outside itself');
check(runCli(cli, ['view', '--help']).status === 0, 'view --help exits 0');

// --- bad input: exit 2 and the file named ---
const bad = (what, prepare, name) => {
  const dir = join(work, `bad_${what}`);
  cpSync(run, dir, { recursive: true });
  prepare(dir);
  const b = runCli(cli, ['view', dir]);
  check(b.status === 2 && b.output.includes(name) && !b.output.includes('terminate'),
    `${what}: exit 2 naming ${name} (${b.status}: ${b.output.trim().split('\n')[0]})`);
};
{
  const b = runCli(cli, ['view', join(work, 'no_such_dir')]);
  check(b.status === 2 && b.output.includes('no_such_dir'), `missing directory: exit 2 (${b.output.trim()})`);
}
bad('missing_states', (d) => unlinkSync(join(d, 'states.csv')), 'states.csv');
bad('malformed_summary', (d) => writeFileSync(join(d, 'summary.json'), '{"agents": [1, 2'), 'summary.json');
bad('malformed_map', (d) => writeFileSync(join(d, 'map.json'), '{"bounds": 3}'), 'map.json');
bad('malformed_trajectories', (d) => writeFileSync(join(d, 'trajectories.jsonl'), '{"agent": 0, "kind": "new"}\n'), 'trajectories.jsonl');
bad('truncated_states', (d) => writeFileSync(join(d, 'states.csv'), 't,agent,x,y,z,vx,vy,vz\n0,0,1,2\n'), 'states.csv');

// --- the page in headless Chromium ---
const summary = JSON.parse(readFileSync(join(run, 'summary.json'), 'utf8'));
const expectedDrones = summary.agents.length;
// The simulator time-stamps every counted delay check failure, brake and detour.
const counted = summary.agents.reduce((n, a) => n + a.delay_check_failures + a.emergency_stops + a.give_ways, 0);
const stamped = summary.agents.reduce((n, a) => n + (a.events || []).length, 0);
check(counted === stamped, `summary.json: ${stamped} time-stamped events for ${counted} counted ones`);
const profile = mkdtempSync(join(tmpdir(), 'swarmplan-chromium-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: chromiumPath,
  headless: true,
  viewport: { width: 1280, height: 760 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const tab = context.pages()[0] || (await context.newPage());
  const errors = [];
  const external = [];
  tab.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  tab.on('pageerror', (e) => errors.push(String(e)));
  tab.on('request', (q) => { if (!/^(file|data|blob):/.test(q.url())) external.push(q.url()); });
  await tab.goto(pathToFileURL(page).href);
  await tab.waitForFunction(() => window.swarmplanViewer && window.swarmplanViewer.ready, null, { timeout: 20000 })
    .catch(() => errors.push('window.swarmplanViewer never became ready'));
  check(errors.length === 0, `no console error (${errors.join(' | ')})`);
  check(external.length === 0, `no network request (${external.join(' ')})`);
  const viewer = await tab.evaluate(() => ({
    drones: window.swarmplanViewer.droneCount, obstacles: window.swarmplanViewer.obstacleCount,
    tEnd: window.swarmplanViewer.tEnd, events: window.swarmplanViewer.data.events,
  }));
  check(viewer.drones === expectedDrones, `drone objects in the scene: ${viewer.drones}, drones in the run: ${expectedDrones}`);
  const kinds = new Set(['delay_check_failure', 'emergency_stop', 'detour']);
  check(viewer.events.filter((e) => kinds.has(e.kind)).length === stamped &&
    viewer.events.some((e) => e.kind === 'closest_approach'),
  `timeline: ${viewer.events.length} events (the ${stamped} stamped ones and the closest approach)`);
  const canvas = tab.locator('canvas');
  await tab.evaluate(() => window.swarmplanViewer.setTime(0));
  const at0 = await canvas.screenshot();
  await tab.evaluate(() => window.swarmplanViewer.setTime(5));
  const at5 = await canvas.screenshot();
  check(!at0.equals(at5), `the picture at t = 5 s differs from t = 0 (${at0.length} / ${at5.length} bytes)`);

  // Click drone 0 where it is drawn: its panel shows its state and summary counters.
  const p = await tab.evaluate(() => window.swarmplanViewer.screenPositionOf(0));
  await tab.mouse.click(p.x, p.y);
  const panel = await tab.locator('#sp-drone').innerText();
  check(/speed m\/s/.test(panel) && /replans/.test(panel), `clicking drone 0 shows its state and counters (${panel.split('\n').slice(0, 3).join(' ')})`);

  // Play at 2x for a moment, pause; a click on the first event of the list jumps to it.
  await tab.evaluate(() => window.swarmplanViewer.setTime(0));
  await tab.selectOption('#sp-speed', '2');
  await tab.click('#sp-play');
  // 0.5 s of wall time at 2x is 1 s of replay; on a loaded machine the browser's frames come
  // late, so wait (up to 10 s) until the replay has passed 0.5 s rather than a fixed 0.5 s.
  const started = Date.now();
  await tab.waitForFunction(() => window.swarmplanViewer.getTime() > 0.5, null, { timeout: 10000 }).catch(() => {});
  const waited = (Date.now() - started) / 1000;
  const played = await tab.evaluate(() => { window.swarmplanViewer.pause(); return window.swarmplanViewer.getTime(); });
  check(played > 0.5, `Play at 2x advances the replay (t = ${played.toFixed(2)} s after ${waited.toFixed(2)} s of wall time)`);
  check(await tab.locator('#sp-play').innerText() === 'Play', 'paused: the button offers Play again');
  await tab.click('#sp-list div >> nth=0');
  const jumped = await tab.evaluate(() => window.swarmplanViewer.getTime());
  check(Math.abs(jumped - viewer.events[0].t) < 1e-6, `clicking the first event jumps to it (t = ${jumped})`);

  if (args.screenshot) {
    const at = Number(args.at || 5);
    await tab.evaluate((t) => window.swarmplanViewer.setTime(t), at);
    await tab.screenshot({ path: resolve(args.screenshot) });
    console.log(`screenshot at t = ${at} s -> ${args.screenshot}`);
  }
  check(errors.length === 0, `still no console error (${errors.join(' | ')})`);
} finally {
  await context.close();
  rmSync(profile, { recursive: true, force: true });
}
if (failed() > 0) {
  console.error(`view_test: ${failed()} check(s) failed`);
  process.exit(1);
}
console.log('view_test: all checks passed');
