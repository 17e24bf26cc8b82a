// Test of `swarmplan export --format mcap`: the MCAP of a fresh run reads back with @mcap/core
// with the expected channels, Foxglove schemas and message counts; bad input exits 2.
//   node mcap_test.mjs --cli build/swarmplan --work DIR [--run RUN_DIR]
import { McapIndexedReader } from '@mcap/core';
import { mkdirSync, readFileSync, rmSync, statSync, mkdtempSync } from 'node:fs';
import { open } from 'node:fs/promises';
import { dirname, join, resolve } from 'node:path';
import { tmpdir } from 'node:os';
import { fileURLToPath } from 'node:url';
import { check, failed, makeRun, parseArgs, runCli } from './run_cli.mjs';
import { checkSchema } from './schema_check.mjs';

const args = parseArgs(process.argv.slice(2));
const source = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const cli = resolve(args.cli || `${source}/build/swarmplan`);
const work = resolve(args.work || mkdtempSync(join(tmpdir(), 'swarmplan-mcap-')));
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });

const run = args.run ? resolve(args.run) : makeRun(cli, source, join(work, 'run'));
const out = join(work, 'replay.mcap');
const r = runCli(cli, ['export', run, '--format', 'mcap', '--out', out]);
check(r.status === 0, `swarmplan export writes the MCAP (${r.output.trim()})`);
check(runCli(cli, ['export', '--help']).status === 0, 'export --help exits 0');
const badFormat = runCli(cli, ['export', run, '--format', 'bag']);
check(badFormat.status === 2, `--format bag: exit 2 (${badFormat.output.trim().split('\n')[0]})`);
const noDir = runCli(cli, ['export', join(work, 'no_such_dir'), '--format', 'mcap']);
check(noDir.status === 2 && noDir.output.includes('no_such_dir'), `missing directory: exit 2 (${noDir.output.trim()})`);

// Expected counts, from the run's files.
const summary = JSON.parse(readFileSync(join(run, 'summary.json'), 'utf8'));
const drones = summary.agents.length;
const published = readFileSync(join(run, 'trajectories.jsonl'), 'utf8').split('\n').filter((l) => l.trim()).length;

const handle = await open(out, 'r');
try {
  const size = BigInt(statSync(out).size);
  const reader = await McapIndexedReader.Initialize({
    readable: {
      size: async () => size,
      read: async (offset, length) => {
        const buffer = new Uint8Array(Number(length));
        await handle.read(buffer, 0, Number(length), Number(offset));
        return buffer;
      },
    },
  });
  const topics = new Map([...reader.channelsById.values()].map((c) => [c.topic, c]));
  check(['/obstacles', '/drones', '/trajectories', '/events'].every((t) => topics.has(t)),
    `channels: ${[...topics.keys()].join(' ')}`);
  const schemaOf = (topic) => reader.schemasById.get(topics.get(topic)?.schemaId)?.name;
  check(schemaOf('/obstacles') === 'foxglove.SceneUpdate' && schemaOf('/drones') === 'foxglove.SceneUpdate' &&
    schemaOf('/trajectories') === 'foxglove.SceneUpdate' && schemaOf('/events') === 'foxglove.Log',
  `schemas: ${[...reader.schemasById.values()].map((s) => s.name).join(' ')}`);
  const counts = new Map();
  let lastTime = -1n;
  let ordered = true;
  let droneEntities = -1;
  let obstacleShapes = -1;
  const decoder = new TextDecoder();
  const problems = [];
  for await (const m of reader.readMessages()) {
    const channel = reader.channelsById.get(m.channelId);
    const topic = channel.topic;
    // Every message against the JSON schema stored in the file.
    const schema = JSON.parse(decoder.decode(reader.schemasById.get(channel.schemaId).data));
    problems.push(...checkSchema(schema, JSON.parse(decoder.decode(m.data)), `${topic}#${m.sequence}`));
    counts.set(topic, (counts.get(topic) || 0) + 1);
    if (m.logTime < lastTime) ordered = false;
    lastTime = m.logTime;
    if (topic === '/drones' && droneEntities < 0) droneEntities = JSON.parse(decoder.decode(m.data)).entities.length;
    if (topic === '/obstacles') {
      const e = JSON.parse(decoder.decode(m.data)).entities[0];
      obstacleShapes = e.cubes.length + e.cylinders.length;
    }
  }
  check(problems.length === 0, `every message matches its Foxglove schema (${problems.slice(0, 3).join('; ')})`);
  const total = [...counts.values()].reduce((a, b) => a + b, 0);
  check(reader.statistics && Number(reader.statistics.messageCount) === total, `statistics: ${reader.statistics?.messageCount} messages, read ${total}`);
  check(counts.get('/obstacles') === 1, `one obstacle update (${counts.get('/obstacles')})`);
  const map = JSON.parse(readFileSync(join(run, 'map.json'), 'utf8'));
  check(obstacleShapes === map.obstacles.length, `obstacle shapes ${obstacleShapes} = map.json's ${map.obstacles.length}`);
  check(counts.get('/trajectories') === published, `one trajectory update per published message (${counts.get('/trajectories')} / ${published})`);
  check(droneEntities === drones, `drone entities per update: ${droneEntities}, drones: ${drones}`);
  check((counts.get('/drones') || 0) > 10, `drone updates: ${counts.get('/drones')}`);
  check((counts.get('/events') || 0) >= 1, `events (at least the closest approach): ${counts.get('/events')}`);
  check(ordered, 'messages in log time order');
} finally {
  await handle.close();
}
if (failed() > 0) {
  console.error(`mcap_test: ${failed()} check(s) failed`);
  process.exit(1);
}
console.log('mcap_test: all checks passed');
