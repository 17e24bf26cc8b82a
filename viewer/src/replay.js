// The replay page of `swarmplan view`: reads the replay data (viz::loadReplayData, embedded as
// <script id="replay-data" type="application/json">) and replays the run in 3D with three.js.
// World frame: z up, metres; time: seconds of the run's clock.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { Line2 } from 'three/examples/jsm/lines/Line2.js';
import { LineGeometry } from 'three/examples/jsm/lines/LineGeometry.js';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import { buildUi, EVENT_COLORS } from './ui.js';
import { lastAtOrBefore, stateIndex } from './timeline.js';

// The palette of the top views (viz::agentColor).
const PALETTE = [
  [0.12, 0.47, 0.71], [0.84, 0.15, 0.16], [0.17, 0.63, 0.17], [1.0, 0.5, 0.05],
  [0.58, 0.4, 0.74], [0.55, 0.34, 0.29], [0.89, 0.47, 0.76], [0.5, 0.5, 0.5],
  [0.74, 0.74, 0.13], [0.09, 0.75, 0.81],
];
const agentColor = (i) => new THREE.Color(...PALETTE[i % PALETTE.length]);

function readData() {
  const element = document.getElementById('replay-data');
  if (!element) throw new Error('replay page without its data (#replay-data)');
  return JSON.parse(element.textContent);
}

function addObstacles(scene, data) {
  // See-through, so that a drone behind an obstacle stays visible.
  const material = new THREE.MeshLambertMaterial({ color: 0x8a8f98, transparent: true, opacity: 0.55, depthWrite: false });
  const edges = new THREE.LineBasicMaterial({ color: 0x5a5f68, transparent: true, opacity: 0.6 });
  for (const o of data.obstacles) {
    let geometry;
    const mesh = new THREE.Mesh(undefined, material);
    if (o.type === 'box') {
      const size = [0, 1, 2].map((a) => o.max[a] - o.min[a]);
      geometry = new THREE.BoxGeometry(...size);
      mesh.position.set(...[0, 1, 2].map((a) => 0.5 * (o.max[a] + o.min[a])));
    } else {
      geometry = new THREE.CylinderGeometry(o.radius, o.radius, o.z_max - o.z_min, 32);
      geometry.rotateX(Math.PI / 2); // three's cylinders stand on y; ours on z
      mesh.position.set(o.center[0], o.center[1], 0.5 * (o.z_min + o.z_max));
    }
    mesh.geometry = geometry;
    mesh.userData.kind = 'obstacle';
    mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 30), edges));
    scene.add(mesh);
  }
}

function addGround(scene, data) {
  const [x0, y0] = data.bounds.min;
  const [x1, y1] = data.bounds.max;
  const size = Math.max(x1 - x0, y1 - y0);
  const grid = new THREE.GridHelper(Math.ceil(size), Math.ceil(size), 0xb0b4ba, 0xd8dade);
  grid.rotateX(Math.PI / 2);
  grid.position.set(0.5 * (x0 + x1), 0.5 * (y0 + y1), data.bounds.min[2]);
  scene.add(grid);
  const box = new THREE.Box3(new THREE.Vector3(...data.bounds.min), new THREE.Vector3(...data.bounds.max));
  scene.add(new THREE.Box3Helper(box, 0xc0c4ca));
}

/// A wide line (LineMaterial widths are pixels); show(points) draws the flat [x,y,z,...] points.
const lineMaterials = [];
function makeLine(options) {
  const material = new LineMaterial({ linewidth: 2, ...options });
  lineMaterials.push(material);
  const line = new Line2(new LineGeometry(), material);
  line.frustumCulled = false;
  line.visible = false;
  let shown = null;
  line.show = (points) => {
    if (points === shown) return; // the same message: keep its geometry
    shown = points;
    line.geometry.dispose();
    line.geometry = new LineGeometry();
    line.geometry.setPositions(points.length >= 6 ? points : [...points, ...points]);
    if (material.dashed) line.computeLineDistances();
  };
  return line;
}

function makeDrones(scene, data) {
  const drones = [];
  const n = data.run.num_agents;
  for (let i = 0; i < n; ++i) {
    const color = agentColor(i);
    const radius = data.agents[i].radius;
    const body = new THREE.Mesh(
      new THREE.SphereGeometry(radius, 24, 16),
      new THREE.MeshPhongMaterial({ color, emissive: 0x000000, shininess: 40 }),
    );
    body.userData = { kind: 'drone', agent: i };
    body.name = `drone-${i}`;
    scene.add(body);

    // Trail: the flown path up to now (all of it in one geometry, drawn up to the current state).
    const all = new Float32Array(3 * Math.max(data.times.length, 2));
    data.states.forEach((row, k) => all.set(row.slice(6 * i, 6 * i + 3), 3 * k));
    if (data.times.length < 2) all.set(all.slice(0, 3), 3);
    const trail = makeLine({ color, linewidth: 1.5, transparent: true, opacity: 0.5 });
    trail.show(all);
    trail.visible = true;
    scene.add(trail);

    // Published trajectories known at the current time: committed solid, new dashed and lighter.
    const msgs = data.trajectories[i] || [];
    const committed = makeLine({ color, linewidth: 3 });
    const lighter = color.clone().lerp(new THREE.Color(1, 1, 1), 0.3);
    const fresh = makeLine({ color: lighter, linewidth: 2, dashed: true, dashSize: 0.2, gapSize: 0.12 });
    scene.add(committed, fresh);
    drones.push({
      body, trail, committed, fresh,
      committedMsgs: msgs.filter((m) => m.kind === 'committed' || m.kind === 'brake'),
      newMsgs: msgs.filter((m) => m.kind === 'new'),
    });
  }
  return drones;
}

function main() {
  const data = readData();
  const t0 = data.run.t_start;
  const t1 = data.run.t_end;

  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf4f5f7);
  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 1.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(0.3, -0.5, 1);
  scene.add(sun);
  addGround(scene, data);
  addObstacles(scene, data);
  const drones = makeDrones(scene, data);
  // A halo around the clicked drone.
  const halo = new THREE.Mesh(new THREE.SphereGeometry(1, 24, 16),
    new THREE.MeshBasicMaterial({ color: 0xffd400, transparent: true, opacity: 0.35, depthWrite: false }));
  halo.visible = false;
  scene.add(halo);
  // Around a collision or the closest approach (0.5 s either side) a segment joins the two drones.
  const pairEvents = data.events.filter((e) => e.agents.length === 2);
  const pairs = new THREE.LineSegments(new THREE.BufferGeometry(),
    new THREE.LineBasicMaterial({ vertexColors: true, depthTest: false, transparent: true }));
  pairs.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6 * Math.max(1, pairEvents.length)), 3));
  pairs.geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(6 * Math.max(1, pairEvents.length)), 3));
  pairs.frustumCulled = false;
  pairs.renderOrder = 1;
  scene.add(pairs);

  // Frame where the drones flew (obstacles further out are a zoom away).
  const flown = new THREE.Box3();
  for (const row of data.states) {
    for (let i = 0; i < row.length; i += 6) flown.expandByPoint(new THREE.Vector3(row[i], row[i + 1], row[i + 2]));
  }
  const centre = flown.getCenter(new THREE.Vector3());
  const size = flown.getSize(new THREE.Vector3());
  const span = Math.max(size.x, size.y, 4) + 2;
  const world = Math.max(...[0, 1, 2].map((a) => data.bounds.max[a] - data.bounds.min[a]), span);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 20 * world);
  camera.up.set(0, 0, 1);
  camera.position.set(centre.x, centre.y - 0.65 * span, centre.z + 0.8 * span);

  const ui = buildUi(document.body, data, {
    onTime: (t) => setTime(t),
    onPlay: (on) => (on ? play() : pause()),
    onSpeed: (s) => (speed = s),
  });
  ui.viewport.appendChild(renderer.domElement);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  controls.addEventListener('change', () => render());

  let now = t0;
  let speed = 1;
  let playing = false;
  let lastFrame = 0;
  let selected = -1;

  function stateOf(i, k) {
    const row = data.states[k];
    return { pos: row.slice(6 * i, 6 * i + 3), vel: row.slice(6 * i + 3, 6 * i + 6) };
  }

  function update() {
    const k = stateIndex(data.times, now);
    const near = new Set();
    for (const e of data.events) {
      if ((e.kind === 'collision' || e.kind === 'obstacle_collision' || e.kind === 'emergency_stop') &&
          Math.abs(e.t - now) < 0.5) e.agents.forEach((a) => near.add(a));
    }
    drones.forEach((d, i) => {
      const s = stateOf(i, k);
      d.body.position.set(...s.pos);
      d.body.material.emissive.setHex(near.has(i) ? 0xff0000 : i === selected ? 0x333333 : 0x000000);
      d.trail.geometry.instanceCount = k; // segments 0..k-1 end at state k
      for (const [line, msgs] of [[d.committed, d.committedMsgs], [d.fresh, d.newMsgs]]) {
        const m = lastAtOrBefore(msgs, now);
        // A new trajectory is shown until the committed answer to it (or a later one) arrives.
        const stale = line === d.fresh && m && d.committedMsgs.some((c) => c.t >= m.t && c.t <= now);
        if (m && !stale) {
          line.show(m.points);
          line.visible = true;
        } else {
          line.visible = false;
        }
      }
    });
    let shown = 0;
    const position = pairs.geometry.getAttribute('position');
    const colors = pairs.geometry.getAttribute('color');
    for (const e of pairEvents) {
      if (Math.abs(e.t - now) > 0.5) continue;
      const c = new THREE.Color(EVENT_COLORS[e.kind] || '#444444');
      e.agents.forEach((a, j) => {
        position.setXYZ(2 * shown + j, ...drones[a].body.position.toArray());
        colors.setXYZ(2 * shown + j, c.r, c.g, c.b);
      });
      ++shown;
    }
    position.needsUpdate = true;
    colors.needsUpdate = true;
    pairs.geometry.setDrawRange(0, 2 * shown);
    ui.showTime(now, k);
    halo.visible = selected >= 0;
    if (selected >= 0) {
      halo.position.copy(drones[selected].body.position);
      halo.scale.setScalar(2.5 * data.agents[selected].radius);
      ui.showDrone(selected, stateOf(selected, k));
    }
  }

  function render() {
    const w = ui.viewport.clientWidth || 800;
    const h = ui.viewport.clientHeight || 600;
    if (renderer.domElement.width !== Math.floor(w * renderer.getPixelRatio()) ||
        renderer.domElement.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h);
      for (const m of lineMaterials) m.resolution.set(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
    renderer.render(scene, camera);
  }

  function setTime(t) {
    now = Math.min(t1, Math.max(t0, Number(t)));
    update();
    render();
    return now;
  }

  function frame(ms) {
    if (!playing) return;
    if (lastFrame) now += ((ms - lastFrame) / 1000) * speed;
    lastFrame = ms;
    if (now >= t1) {
      now = t1;
      pause();
    }
    setTime(now);
    if (playing) requestAnimationFrame(frame);
  }
  function play() {
    if (now >= t1) now = t0;
    playing = true;
    lastFrame = 0;
    ui.showPlaying(true);
    requestAnimationFrame(frame);
  }
  function pause() {
    playing = false;
    ui.showPlaying(false);
  }
  function selectDrone(i) {
    selected = i;
    if (i < 0) ui.hideDrone();
    setTime(now);
  }

  // Clicking a drone shows its state and its counters from summary.json.
  const raycaster = new THREE.Raycaster();
  let down = null;
  renderer.domElement.addEventListener('pointerdown', (e) => (down = [e.clientX, e.clientY]));
  renderer.domElement.addEventListener('pointerup', (e) => {
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return; // a drag
    const r = renderer.domElement.getBoundingClientRect();
    const pointer = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    const hit = raycaster.intersectObjects(drones.map((d) => d.body))[0];
    selectDrone(hit ? hit.object.userData.agent : -1);
  });
  window.addEventListener('resize', () => render());

  setTime(t0);
  let droneCount = 0;
  scene.traverse((o) => { if (o.userData.kind === 'drone') ++droneCount; });
  window.swarmplanViewer = {
    droneCount,
    obstacleCount: data.obstacles.length,
    eventCount: data.events.length,
    tStart: t0,
    tEnd: t1,
    setTime,
    getTime: () => now,
    play,
    pause,
    selectDrone,
    /// Where drone i is drawn, in client (CSS pixel) coordinates.
    screenPositionOf(i) {
      const v = drones[i].body.position.clone().project(camera);
      const r = renderer.domElement.getBoundingClientRect();
      return { x: r.left + ((v.x + 1) / 2) * r.width, y: r.top + ((1 - v.y) / 2) * r.height };
    },
    data,
    ready: true,
  };
}

try {
  main();
} catch (e) {
  console.error(`swarmplan viewer: ${e && e.stack ? e.stack : e}`);
  const p = document.createElement('pre');
  p.textContent = `The replay could not start: ${e && e.message ? e.message : e}`;
  document.body.appendChild(p);
}
