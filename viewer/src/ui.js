// The replay page's controls: time slider with the event timeline under it, play/pause, speed,
// the event list and the panel of the clicked drone.

export const EVENT_COLORS = {
  collision: '#d62728',
  obstacle_collision: '#8c1c13',
  closest_approach: '#9467bd',
  delay_check_failure: '#ff7f0e',
  emergency_stop: '#e31a8c',
  give_way: '#2ca02c',
  peer_flagged: '#7f7f7f',
};

const CSS = `
html, body { margin: 0; height: 100%; font: 13px/1.35 system-ui, sans-serif; color: #222; background: #f4f5f7; }
#sp-root { display: grid; grid-template-columns: minmax(0, 1fr) 300px; grid-template-rows: minmax(0, 1fr) auto; height: 100vh; }
#sp-viewport { position: relative; overflow: hidden; min-height: 200px; min-width: 0; }
#sp-viewport canvas { display: block; position: absolute; left: 0; top: 0; }
#sp-side { grid-row: 1 / 3; grid-column: 2; min-width: 0; overflow-y: auto; padding: 8px 10px; border-left: 1px solid #ccd; background: #fff; }
#sp-side h2 { font-size: 14px; margin: 10px 0 4px; }
#sp-bar { grid-row: 2; grid-column: 1; min-width: 0; padding: 6px 10px; border-top: 1px solid #ccd; background: #fff; }
#sp-bar .row { display: flex; flex-wrap: wrap; align-items: center; gap: 4px 8px; }
#sp-slider { flex: 1; }
#sp-time { font-variant-numeric: tabular-nums; min-width: 120px; }
#sp-events { position: relative; height: 14px; margin: 2px 0 0 0; background: #eef0f3; border-radius: 3px; }
#sp-events span { position: absolute; top: 1px; width: 4px; height: 12px; margin-left: -2px; border-radius: 1px; cursor: pointer; }
#sp-list div { cursor: pointer; padding: 1px 2px; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
#sp-list div:hover { background: #eef0f3; }
#sp-list i, .sp-key i { display: inline-block; width: 9px; height: 9px; margin-right: 5px; border-radius: 2px; }
#sp-drone table { border-collapse: collapse; width: 100%; table-layout: fixed; font-size: 12px; }
#sp-drone td { padding: 0 6px 0 0; vertical-align: top; overflow: hidden; text-overflow: ellipsis; white-space: nowrap; }
#sp-drone td:first-child { width: 58%; color: #555; }
.sp-key { margin-right: 8px; white-space: nowrap; }
#sp-hint { position: absolute; left: 8px; top: 6px; color: #555; background: rgba(255,255,255,.75); padding: 2px 6px; border-radius: 3px; }
`;

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

const fmt = (v) => (typeof v === 'number' ? (Number.isInteger(v) ? String(v) : v.toFixed(3)) : JSON.stringify(v));

export function buildUi(parent, data, handlers) {
  const t0 = data.run.t_start;
  const t1 = data.run.t_end;
  const span = Math.max(t1 - t0, 1e-6);
  parent.appendChild(el('style', {}, CSS));
  const root = el('div', { id: 'sp-root' });
  const viewport = el('div', { id: 'sp-viewport' });
  viewport.appendChild(el('div', { id: 'sp-hint' },
    'drag: orbit, right-drag: pan, wheel: zoom, click a drone: its state'));
  const side = el('div', { id: 'sp-side' });
  const bar = el('div', { id: 'sp-bar' });
  root.append(viewport, side, bar);
  parent.appendChild(root);

  // Bottom bar: play/pause, speed, time, slider; the event marks under the slider.
  const row = el('div', { class: 'row' });
  const playButton = el('button', { id: 'sp-play', type: 'button' }, 'Play');
  const speed = el('select', { id: 'sp-speed', title: 'replay speed' });
  for (const s of [0.25, 0.5, 1, 2, 4, 8]) {
    const o = el('option', { value: String(s) }, `${s}x`);
    if (s === 1) o.selected = true;
    speed.appendChild(o);
  }
  const time = el('span', { id: 'sp-time' });
  const slider = el('input', { id: 'sp-slider', type: 'range', min: String(t0), max: String(t1), step: '0.01', value: String(t0) });
  row.append(playButton, speed, time, slider);
  const marks = el('div', { id: 'sp-events', title: 'events' });
  const legend = el('div', { class: 'row' });
  for (const [kind, color] of Object.entries(EVENT_COLORS)) {
    const k = el('span', { class: 'sp-key' });
    const i = el('i');
    i.style.background = color;
    k.append(i, kind.replaceAll('_', ' '));
    legend.appendChild(k);
  }
  const lines = el('span', { class: 'sp-key' }, 'trajectories: committed solid, new (under delay check) dashed');
  legend.appendChild(lines);
  bar.append(row, marks, legend);

  let playing = false;
  playButton.addEventListener('click', () => handlers.onPlay(!playing));
  speed.addEventListener('change', () => handlers.onSpeed(Number(speed.value)));
  slider.addEventListener('input', () => handlers.onTime(Number(slider.value)));

  // Side panel: the run, the events, the clicked drone.
  const r = data.run;
  side.appendChild(el('h2', {}, `${r.scenario || 'run'}`));
  side.appendChild(el('div', {}, `mode ${r.mode || '?'}, delay ${r.delay_ms} ms, ${r.num_agents} drones, ` +
    `${data.obstacles.length} obstacles, t = ${t0.toFixed(2)} .. ${t1.toFixed(2)} s`));
  if (r.partial) {
    side.appendChild(el('div', { id: 'sp-partial', style: 'color:#b00' },
      `partial recording: ${r.partial_reason || 'the run did not finish'}`));
  }
  const drone = el('div', { id: 'sp-drone' });
  side.appendChild(el('h2', {}, 'Drone'));
  side.appendChild(drone);
  drone.textContent = 'click a drone';
  side.appendChild(el('h2', {}, `Events (${data.events.length})`));
  const list = el('div', { id: 'sp-list' });
  side.appendChild(list);
  for (const e of data.events) {
    const color = EVENT_COLORS[e.kind] || '#444';
    const m = el('span', { title: `${e.t.toFixed(2)} s: ${e.text}` });
    m.style.left = `${(100 * (e.t - t0)) / span}%`;
    m.style.background = color;
    m.addEventListener('click', () => handlers.onTime(e.t));
    marks.appendChild(m);
    const item = el('div', { title: e.text });
    const i = el('i');
    i.style.background = color;
    item.append(i, `${e.t.toFixed(2)} s  ${e.text}`);
    item.addEventListener('click', () => handlers.onTime(e.t));
    list.appendChild(item);
  }

  return {
    viewport,
    showTime(t) {
      time.textContent = `t = ${t.toFixed(2)} s / ${t1.toFixed(2)}`;
      slider.value = String(t);
    },
    showPlaying(on) {
      playing = on;
      playButton.textContent = on ? 'Pause' : 'Play';
    },
    showDrone(i, state) {
      const speedMps = Math.hypot(...state.vel);
      const rows = [
        ['drone', i],
        ['position m', state.pos.map((v) => v.toFixed(2)).join(', ')],
        ['speed m/s', speedMps.toFixed(2)],
        ['radius m', data.agents[i].radius],
      ];
      for (const [k, v] of Object.entries(data.agents[i].summary || {})) {
        if (k !== 'id' && (v === null || typeof v !== 'object')) rows.push([k, v]);
      }
      const table = el('table');
      for (const [k, v] of rows) {
        const tr = el('tr');
        const text = typeof v === 'string' ? v : fmt(v);
        tr.append(el('td', { title: k }, k), el('td', { title: text }, text));
        table.appendChild(tr);
      }
      drone.replaceChildren(table);
    },
    hideDrone() {
      drone.textContent = 'click a drone';
    },
  };
}
