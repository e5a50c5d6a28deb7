// The live view's script (docs/webview.md): reads /events (server-sent events, one JSON
// snapshot each) and draws. The history lives here, in the page: the last 10 s of joints.
// The arm in 3-D is arm3d.js's, from the model at /model; the page's state for scripts and
// tests is window.teleopView.
'use strict';

const HISTORY_S = 10;
const GRASPS = ['TIe', 'TIf', 'TIMe', 'TIMf', 'TIMRe', 'TIMRf', 'tripod', 'sphere', 'disk'];
const GOOD = ['OK', 'TRACKING'];
const WARN = ['NO_COMMAND', 'UNCONFIRMED', 'STALE_COMMAND', 'HOLDING'];

const $ = (id) => document.getElementById(id);
const fmt = (v, d) => (v === null || v === undefined || !isFinite(v)) ? '-' : Number(v).toFixed(d);

Chart.defaults.animation = false;
Chart.defaults.font.size = 10;

const jointCharts = [];
let memberships = null;
let latency = null;
let lastDraw = 0;
let lastDrawCost = 0;  // ms the last drawing took
let latestT = 0;  // the latest snapshot's time, s: the charts' x axis counts back from it
let histogram = null;
let arm3d = null;
const COLOURS = ['#8e24aa', '#00897b', '#1e88e5', '#f4511e', '#3949ab', '#c0ca33'];
const STATUS_COLOURS = { ok: '#2e7d32', warn: '#ef8f00', bad: '#c62828', none: '#9e9e9e' };
const statusClass = (s) => !s ? 'none' : GOOD.includes(s) ? 'ok' : WARN.includes(s) ? 'warn' : 'bad';

// What the page shows, for scripts and tests (docs/webview.md): bounded like the charts.
window.teleopView = {
  model: null,
  arm: null,           // the latest: {stamp_ns, joints, fk_position, ee_pose_position}
  armHistory: [],      // the last 100 of those
  histogram: null,     // {labels, topics: {topic: counts}}
  timeline: null,      // {hand: [...], arm: [...]} as drawn
  snapshots: 0,        // snapshots shown
  skipped: 0,          // snapshots skipped: a newer one came while the page was busy
  drawnPixels: () => arm3d ? arm3d.drawnPixels() : null,
  frames: () => arm3d ? arm3d.frames() : 0,
};

function jointChart(i) {
  const div = document.createElement('div');
  const canvas = document.createElement('canvas');
  canvas.id = 'joint-' + i;
  div.appendChild(canvas);
  $('joints').appendChild(div);
  return new Chart(canvas, {
    type: 'line',
    data: { datasets: [
      { label: 'joint ' + i + ' commanded', data: [], borderColor: '#1565c0', borderWidth: 1.5,
        pointRadius: 0 },
      { label: 'measured', data: [], borderColor: '#e65100', borderWidth: 1.5, pointRadius: 0 } ] },
    options: { maintainAspectRatio: false, parsing: false, normalized: true,
      plugins: { legend: { labels: { boxWidth: 10 } } },
      scales: { x: { type: 'linear', title: { display: false },
                     ticks: { maxTicksLimit: 6, callback: (v) => (v - latestT).toFixed(0) + ' s' } } } }
  });
}

function barChart(canvas, labels, datasets, yTitle) {
  return new Chart(canvas, {
    type: 'bar',
    data: { labels, datasets },
    options: { maintainAspectRatio: false,
      scales: { y: { beginAtZero: true, title: { display: !!yTitle, text: yTitle } } } }
  });
}

function badge(el, status) {
  el.textContent = status || 'no state';
  el.className = 'badge ' + statusClass(status);
}

// Each server's status over the last window_s seconds: one row per server, a bar per
// segment, coloured like the badges.
function timeline(servers, windowS) {
  const canvas = $('timeline');
  if (canvas.clientWidth > 0 && canvas.width !== canvas.clientWidth) canvas.width = canvas.clientWidth;
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height, left = 44, top = 4, row = 26;
  ctx.clearRect(0, 0, w, h);
  ctx.font = '11px sans-serif';
  ctx.textBaseline = 'middle';
  const x = (t) => left + (w - left - 4) * (1 + t / windowS);
  const drawn = {};
  ['hand', 'arm'].forEach((name, i) => {
    const y = top + i * row;
    ctx.fillStyle = '#222';
    ctx.fillText(name, 2, y + row / 2 - 2);
    ctx.fillStyle = '#eceff1';
    ctx.fillRect(left, y, w - left - 4, row - 6);
    const segments = (servers[name] && servers[name].timeline) || [];
    for (const s of segments) {
      const x0 = x(s.from_s), x1 = Math.max(x(s.to_s), x0 + 1);
      ctx.fillStyle = STATUS_COLOURS[statusClass(s.status)];
      ctx.fillRect(x0, y, x1 - x0, row - 6);
      if (x1 - x0 > 8 * s.status.length) {
        ctx.fillStyle = '#fff';
        ctx.fillText(s.status, x0 + 3, y + row / 2 - 3);
      }
    }
    drawn[name] = segments;
  });
  ctx.fillStyle = '#666';
  for (let t = -windowS; t <= 0; t += windowS / 6) {
    const label = t.toFixed(0) + ' s';
    ctx.fillText(label, Math.min(x(t), w - 4 - ctx.measureText(label).width), top + 2 * row + 6);
  }
  window.teleopView.timeline = drawn;
}

// The whole run's latencies per topic on the snapshot's bins, as shares of the samples;
// only the bins from the first to the last that holds any.
function latencyHistogram(s) {
  const edges = s.latency_bin_edges_ms || [];
  const label = (i) => i === 0 ? '< ' + edges[0] : i === edges.length ? '>= ' + edges[edges.length - 1]
                                 : Number(edges[i - 1].toPrecision(2)).toString();
  const topics = s.topics.filter((t) => t.latency_count > 0 && t.latency_bins);
  let lo = edges.length, hi = 0;
  for (const t of topics)
    t.latency_bins.forEach((c, i) => { if (c > 0) { lo = Math.min(lo, i); hi = Math.max(hi, i); } });
  if (lo > hi) return;
  if (!histogram) {
    histogram = new Chart($('histogram'), {
      type: 'bar',
      data: { labels: [], datasets: [] },
      options: { maintainAspectRatio: false, plugins: { legend: { labels: { boxWidth: 10 } } },
        scales: { x: { title: { display: true, text: 'latency from the operator sample, ms (bin start)' } },
                  y: { beginAtZero: true, title: { display: true, text: '% of samples' } } } }
    });
  }
  const labels = [];
  for (let i = lo; i <= hi; ++i) labels.push(label(i));
  histogram.data.labels = labels;
  const shown = {};
  topics.forEach((t, k) => {
    let ds = histogram.data.datasets.find((d) => d.label === t.topic);
    if (!ds) {
      ds = { label: t.topic, data: [], backgroundColor: COLOURS[histogram.data.datasets.length % COLOURS.length] };
      histogram.data.datasets.push(ds);
    }
    ds.data = t.latency_bins.slice(lo, hi + 1).map((c) => 100 * c / t.latency_count);
    shown[t.topic] = t.latency_bins.slice();
  });
  window.teleopView.histogram = { labels, topics: shown };
}

// The arm: drawn from the model, its joints and target; the page's flange against the
// arm server's ee_pose.
function arm(a, draw) {
  if (!arm3d) return;
  const fk = arm3d.update(a, draw);
  const model = window.teleopView.model;
  if (a && a.joints && a.joints.length && a.joints.length !== model.dof) {
    $('arm-note').textContent = 'teleop/arm/state carries ' + a.joints.length + ' joints, the model ' +
      model.name + ' ' + model.dof + ': start the monitor with the arm server\'s --arm-model.';
    return;
  }
  if (!fk || !a.stamp_ns) return;
  const v = { stamp_ns: a.stamp_ns, joints: a.joints.slice(), fk_position: fk.position,
              ee_pose_position: a.ee_pose ? a.ee_pose.position : null };
  window.teleopView.arm = v;
  const h = window.teleopView.armHistory;
  h.push(v);
  while (h.length > 100) h.shift();
  const e = v.ee_pose_position;
  const d = e ? Math.hypot(fk.position[0] - e[0], fk.position[1] - e[1], fk.position[2] - e[2]) : NaN;
  const el = $('arm3d');
  el.dataset.fkPosition = fk.position.join(',');
  el.dataset.stampNs = a.stamp_ns;
  $('arm-note').textContent = 'flange (' + fk.position.map((x) => x.toFixed(3)).join(', ') +
    ') m; this page\'s kinematics vs the arm server\'s ee_pose: ' + fmt(d * 1000, 3) + ' mm; target ' +
    (a.target ? '(' + a.target.position.map((x) => x.toFixed(3)).join(', ') + ') m' : '-') +
    '. Drag to turn the view.';
}

function server(name, s) {
  badge($(name + '-status'), s.status);
  $(name + '-since').textContent = fmt(s.since_s, 1);
  $(name + '-age').textContent = fmt(s.last_state_age_s, 2);
  $(name + '-changes').textContent = s.changes === undefined ? '-' : s.changes;
}

function topics(list) {
  const table = $('topics');
  let total = 0;
  for (const t of list) {
    const id = t.topic.replace(/\//g, '-');
    let row = $('row-' + id);
    if (!row) {
      row = table.insertRow();
      row.id = 'row-' + id;
      for (const part of ['name', 'samples', 'rate', 'lost', 'p50', 'p99']) {
        const cell = row.insertCell();
        cell.id = part + '-' + id;
      }
      row.cells[0].textContent = t.topic;
    }
    $('samples-' + id).textContent = t.samples;
    $('rate-' + id).textContent = fmt(t.rate_hz, 1);
    $('lost-' + id).textContent = t.lost;
    $('p50-' + id).textContent = fmt(t.latency_p50_ms, 3);
    $('p99-' + id).textContent = fmt(t.latency_p99_ms, 3);
    total += t.samples;
  }
  $('total-samples').textContent = total;
}

function show(s) {
  const t = s.time_ns / 1e9;
  latestT = t;
  $('time').textContent = new Date(s.time_ns / 1e6).toISOString().substring(11, 23) + ' UTC';
  $('uptime').textContent = fmt(s.uptime_s, 1);
  $('domain').textContent = s.domain;
  $('secured').textContent = s.secured ? 'yes' : 'no';
  topics(s.topics);
  server('hand', s.servers.hand);
  server('arm', s.servers.arm);
  window.teleopView.snapshots += 1;

  const h = s.hand;
  $('mode').textContent = h.mode || '-';
  $('grasp').textContent = h.grasp_name || '-';
  $('grasp-type').textContent = h.grasp_type === undefined ? '-' : h.grasp_type;
  $('progress').textContent = fmt(h.progress, 2);
  $('command-source').textContent = h.command_source || '-';

  // History: one point per snapshot and joint, dropped once older than HISTORY_S.
  const n = Math.max(h.commanded.length, h.measured.length);
  while (jointCharts.length < n) jointCharts.push(jointChart(jointCharts.length));
  for (let i = 0; i < n; ++i) {
    const ds = jointCharts[i].data.datasets;
    if (i < h.commanded.length) ds[0].data.push({ x: t, y: h.commanded[i] });
    if (i < h.measured.length) ds[1].data.push({ x: t, y: h.measured[i] });
    for (const d of ds) while (d.data.length && d.data[0].x < t - HISTORY_S) d.data.shift();
  }

  if (!memberships) {
    memberships = barChart($('memberships'), GRASPS,
      [{ label: 'α membership', data: new Array(9).fill(0), backgroundColor: '#5c6bc0' }]);
    memberships.options.scales.y.max = 1;
  }
  memberships.data.datasets[0].data = h.memberships || new Array(9).fill(0);
  $('memberships-note').textContent = h.memberships
    ? "Paper 1's fuzzy memberships α of the latest hand command."
    : 'The latest hand command carries no memberships (mode ' + (h.mode || 'none') + ').';

  const lat = s.topics.filter((x) => x.latency_count > 0);
  if (!latency) {
    latency = barChart($('latency'), [], [
      { label: 'p50', data: [], backgroundColor: '#26a69a' },
      { label: 'p99', data: [], backgroundColor: '#ef5350' }], 'ms (log scale)');
    latency.options.scales.y = { type: 'logarithmic', title: { display: true, text: 'ms (log scale)' } };
  }
  latency.data.labels = lat.map((x) => x.topic);
  latency.data.datasets[0].data = lat.map((x) => x.latency_p50_ms);
  latency.data.datasets[1].data = lat.map((x) => x.latency_p99_ms);

  // Charts are redrawn at most 5 times a second, and never more than a fifth of the page's
  // time: the next drawing waits four times as long as the last one took (a loaded machine's
  // software renderer takes seconds for one, and a page that draws all the time answers
  // nothing else). The numbers above change at every snapshot the page takes.
  const now = performance.now();
  const draw = now - lastDraw >= Math.max(200, 5 * lastDrawCost);
  if (draw) {
    lastDraw = now;
    for (const c of jointCharts) {
      c.options.scales.x.min = t - HISTORY_S;
      c.options.scales.x.max = t;
      c.update('none');
    }
    memberships.update('none');
    latency.update('none');
    latencyHistogram(s);
    if (histogram) histogram.update('none');
    timeline(s.servers, s.timeline_window_s || 60);
  }
  arm(s.arm, draw);
  if (draw) lastDrawCost = performance.now() - now;
}

// Only the newest snapshot is shown: the ones that came while the page was busy are skipped
// (and counted), so a page that falls behind catches up at once instead of working through
// a backlog.
let pending = null;
function take(data) {
  if (pending !== null) window.teleopView.skipped += 1;
  else setTimeout(() => { const d = pending; pending = null; show(JSON.parse(d)); }, 0);
  pending = data;
}

function connect() {
  const events = new EventSource('/events');
  events.onopen = () => { $('conn').textContent = 'live'; $('conn').className = ''; };
  events.onmessage = (e) => take(e.data);
  events.onerror = () => { $('conn').textContent = 'disconnected, retrying'; $('conn').className = 'down'; };
}
// The model first (the 3-D view needs it), then the stream; without WebGL the rest works.
fetch('/model').then((r) => r.json()).then((model) => {
  window.teleopView.model = model;
  $('arm-model').textContent = model ? model.name + ' (' + model.dof + ' joints, ' +
                                       model.convention + ' DH; ' + model.source + ')' : 'none';
  try {
    if (model) arm3d = Arm3d.create($('arm3d'), model);
  } catch (e) {
    $('arm-note').textContent = 'No 3-D view: ' + e.message;
  }
}).catch((e) => { $('arm-note').textContent = 'No arm model: ' + e.message; })
  .finally(connect);
