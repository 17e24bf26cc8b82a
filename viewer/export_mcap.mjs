// Writes the replay data of a run (viz::loadReplayData's JSON, written by `swarmplan export`) as
// an MCAP file for Foxglove: JSON-encoded messages with the Foxglove JSON schemas.
//   node export_mcap.mjs REPLAY.json OUT.mcap
// Topics (log time = the run's time):
//   /obstacles     foxglove.SceneUpdate  once at the start: boxes and cylinders (frame "world")
//   /drones        foxglove.SceneUpdate  every state: one sphere per drone and its last 2 s of path
//   /trajectories  foxglove.SceneUpdate  at every publication: the drone's latest committed
//                                        (solid) and new (thin, lighter) trajectory
//   /events        foxglove.Log          delay check failures, brakes, give-ways, collisions,
//                                        the closest approach
import { McapWriter } from '@mcap/core';
import { SceneUpdate, Log } from '@foxglove/schemas/jsonschema.js';
import { readFileSync, writeFileSync } from 'node:fs';

const PALETTE = [
  [0.12, 0.47, 0.71], [0.84, 0.15, 0.16], [0.17, 0.63, 0.17], [1.0, 0.5, 0.05],
  [0.58, 0.4, 0.74], [0.55, 0.34, 0.29], [0.89, 0.47, 0.76], [0.5, 0.5, 0.5],
  [0.74, 0.74, 0.13], [0.09, 0.75, 0.81],
];
const FRAME = 'world';
const TRAIL_S = 2;
const IDENTITY = { x: 0, y: 0, z: 0, w: 1 };

const color = (i, a = 1, lighten = 0) => {
  const [r, g, b] = PALETTE[i % PALETTE.length].map((c) => c + (1 - c) * lighten);
  return { r, g, b, a };
};
const time = (t) => {
  const ns = BigInt(Math.round(Math.max(0, t) * 1e9));
  return { sec: Number(ns / 1000000000n), nsec: Number(ns % 1000000000n) };
};
const logTime = (t) => BigInt(Math.round(Math.max(0, t) * 1e9));
const point = (p, k) => ({ x: p[3 * k], y: p[3 * k + 1], z: p[3 * k + 2] });
const pose = (x, y, z) => ({ position: { x, y, z }, orientation: IDENTITY });

function entity(t, id, parts) {
  return {
    timestamp: time(t), frame_id: FRAME, id, lifetime: { sec: 0, nsec: 0 }, frame_locked: false,
    metadata: [], arrows: [], cubes: [], spheres: [], cylinders: [], lines: [], triangles: [],
    texts: [], models: [], ...parts,
  };
}

function line(points, rgba, thickness) {
  const n = points.length / 3;
  return {
    type: 0, // LINE_STRIP
    pose: pose(0, 0, 0), thickness, scale_invariant: false,
    points: Array.from({ length: n }, (_, k) => point(points, k)),
    color: rgba, colors: [], indices: [],
  };
}

function obstacleUpdate(data) {
  const grey = { r: 0.55, g: 0.57, b: 0.6, a: 1 };
  const cubes = [];
  const cylinders = [];
  for (const o of data.obstacles) {
    if (o.type === 'box') {
      cubes.push({
        pose: pose(...[0, 1, 2].map((a) => 0.5 * (o.min[a] + o.max[a]))),
        size: { x: o.max[0] - o.min[0], y: o.max[1] - o.min[1], z: o.max[2] - o.min[2] },
        color: grey,
      });
    } else {
      cylinders.push({
        pose: pose(o.center[0], o.center[1], 0.5 * (o.z_min + o.z_max)),
        size: { x: 2 * o.radius, y: 2 * o.radius, z: o.z_max - o.z_min },
        bottom_scale: 1, top_scale: 1, color: grey,
      });
    }
  }
  return { deletions: [], entities: [entity(data.run.t_start, 'obstacles', { cubes, cylinders })] };
}

function droneUpdate(data, k) {
  const t = data.times[k];
  const row = data.states[k];
  const entities = data.agents.map((a, i) => {
    const r = a.radius;
    // The last TRAIL_S of the flown path (the whole trail at every update would grow as T^2).
    const trail = [];
    let first = k;
    while (first > 0 && data.times[first - 1] >= t - TRAIL_S) --first;
    const step = Math.max(1, Math.ceil((k - first) / 20));
    for (let j = first; j < k; j += step) trail.push(...data.states[j].slice(6 * i, 6 * i + 3));
    trail.push(...row.slice(6 * i, 6 * i + 3));
    return entity(t, `drone/${i}`, {
      spheres: [{ pose: pose(row[6 * i], row[6 * i + 1], row[6 * i + 2]), size: { x: 2 * r, y: 2 * r, z: 2 * r }, color: color(i) }],
      lines: trail.length >= 6 ? [line(trail, color(i, 0.6), 0.03)] : [],
      metadata: [{ key: 'speed_mps', value: Math.hypot(...row.slice(6 * i + 3, 6 * i + 6)).toFixed(3) }],
    });
  });
  return { deletions: [], entities };
}

function trajectoryUpdate(i, msg) {
  const committed = msg.kind === 'committed';
  return {
    deletions: [],
    entities: [entity(msg.t, `trajectory/${msg.kind}/${i}`, {
      lines: [line(msg.points, color(i, committed ? 1 : 0.8, committed ? 0 : 0.4), committed ? 0.05 : 0.025)],
      metadata: [{ key: 'seq', value: String(msg.seq) }, { key: 'kind', value: msg.kind }],
    })],
  };
}

/// An in-memory IWritable: the MCAP is small enough to write at once.
class Buffers {
  constructor() { this.parts = []; this.size = 0n; }
  async write(buffer) { this.parts.push(buffer.slice()); this.size += BigInt(buffer.byteLength); }
  position() { return this.size; }
}

async function main() {
  const [input, output] = process.argv.slice(2);
  if (!input || !output) {
    console.error('usage: node export_mcap.mjs REPLAY.json OUT.mcap');
    process.exit(2);
  }
  const data = JSON.parse(readFileSync(input, 'utf8'));
  const sink = new Buffers();
  const writer = new McapWriter({ writable: sink, useStatistics: true, useChunks: true, useSummaryOffsets: true });
  await writer.start({ profile: '', library: 'swarmplan export (@mcap/core)' });
  const schema = async (s) => writer.registerSchema({
    name: s.title, encoding: 'jsonschema', data: new TextEncoder().encode(JSON.stringify(s)),
  });
  const scene = await schema(SceneUpdate);
  const log = await schema(Log);
  const channel = (topic, schemaId) => writer.registerChannel({ topic, schemaId, messageEncoding: 'json', metadata: new Map() });
  const obstacles = await channel('/obstacles', scene);
  const drones = await channel('/drones', scene);
  const trajectories = await channel('/trajectories', scene);
  const events = await channel('/events', log);

  const messages = [];
  const add = (channelId, t, payload) => messages.push({ channelId, t, payload });
  add(obstacles, data.run.t_start, obstacleUpdate(data));
  data.times.forEach((_, k) => add(drones, data.times[k], droneUpdate(data, k)));
  data.trajectories.forEach((list, i) => list.forEach((m) => add(trajectories, m.t, trajectoryUpdate(i, m))));
  const levels = { collision: 4, obstacle_collision: 4, emergency_stop: 3, delay_check_failure: 3 };
  for (const e of data.events) {
    add(events, e.t, { timestamp: time(e.t), level: levels[e.kind] || 2, message: e.text, name: e.kind, file: '', line: 0 });
  }
  messages.sort((a, b) => a.t - b.t); // MCAP readers want log time order within a file
  const encoder = new TextEncoder();
  const sequence = new Map();
  for (const m of messages) {
    const seq = (sequence.get(m.channelId) || 0) + 1;
    sequence.set(m.channelId, seq);
    await writer.addMessage({
      channelId: m.channelId, sequence: seq, logTime: logTime(m.t), publishTime: logTime(m.t),
      data: encoder.encode(JSON.stringify(m.payload)),
    });
  }
  await writer.addMetadata({
    name: 'swarmplan',
    metadata: new Map([['scenario', String(data.run.scenario)], ['mode', String(data.run.mode)],
      ['delay_ms', String(data.run.delay_ms)], ['num_agents', String(data.run.num_agents)], ['run_dir', String(data.run.dir)]]),
  });
  await writer.end();
  writeFileSync(output, Buffer.concat(sink.parts));
  console.log(`export_mcap: ${messages.length} messages on 4 channels -> ${output}`);
}

main().catch((e) => {
  console.error(`export_mcap: ${e && e.stack ? e.stack : e}`);
  process.exit(1);
});
