// The semex map viewer: draws the run's data (the JSON in #semex-data) as SVG and wires pan,
// zoom, the layer toggles, the time slider and the side panel. Map coordinates are metres,
// x right, y up; the SVG's user space is (x, -y) so the map is north up.
'use strict';
(function () {
  const data = JSON.parse(document.getElementById('semex-data').textContent);
  const svg = document.getElementById('map');
  const world = document.getElementById('world');
  const NS = svg.namespaceURI;  // the SVG namespace, read from the page rather than spelled out
  const byId = (id) => document.getElementById(id);

  // ---- small DOM helpers ----
  function S(tag, attrs, parent) {
    const e = document.createElementNS(NS, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function H(tag, attrs, parent, text) {
    const e = document.createElement(tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  const f2 = (v) => Number(v).toFixed(2);
  const f3 = (v) => Number(v).toFixed(3);
  const deg = (rad) => (rad * 180 / Math.PI).toFixed(1) + '°';

  // ---- the data, indexed ----
  const nodeById = new Map(data.nodes.map((n) => [n.id, n]));
  const constructById = new Map(data.constructs.map((c) => [c.id, c]));
  const colourOf = (cid) => (constructById.get(cid) || { colour: '#999999' }).colour;
  const nameOf = (cid) => (cid < 0 ? 'unexplored' : (constructById.get(cid) || { name: 'construct ' + cid }).name);
  const stampOf = (id) => (nodeById.has(id) ? nodeById.get(id).t : Infinity);
  // A TR appears when a node first saw it; a construct with its first node.
  for (const t of data.trs) t.t = Math.min(Infinity, ...t.seen_from.map(stampOf), stampOf(t.closest));
  for (const c of data.constructs) c.t = Math.min(Infinity, ...c.nodes.map(stampOf));

  // ---- layers: each level of the hybrid map is a group of groups ----
  const LEVELS = [
    { key: 'metric', title: 'Metric', what: 'grid, covariances, trajectory', groups: ['grid', 'ellipses', 'path'] },
    { key: 'semantic', title: 'Semantic', what: 'constructs, TRs', groups: ['tint', 'trs', 'labels'] },
    { key: 'topological', title: 'Topological', what: 'image nodes, edges', groups: ['edges', 'loops', 'nodes'] },
    { key: 'truth', title: 'Ground truth', what: 'the true path', groups: ['gt'], off: true },
  ];
  const ORDER = ['grid', 'tint', 'ellipses', 'path', 'gt', 'edges', 'loops', 'trs', 'nodes', 'labels', 'robot'];
  const G = {};
  for (const k of ORDER) G[k] = S('g', { id: 'layer-' + k }, world);

  // ---- drawing ----
  function drawGrid() {
    const g = data.grid;
    if (!g) return;
    const place = { x: g.x, y: -(g.y + g.h), width: g.w, height: g.h, preserveAspectRatio: 'none', class: 'grid-image' };
    S('image', Object.assign({ href: g.cells }, place), G.grid);
    S('image', Object.assign({ href: g.tint }, place), G.tint);
  }

  // The 3-sigma ellipse of a 2x2 covariance [a b; b c] at (x, y).
  function ellipse(x, y, a, b, c, cls, parent, stroke) {
    const m = (a + c) / 2, d = Math.sqrt(((a - c) / 2) ** 2 + b * b);
    const l1 = m + d, l2 = Math.max(m - d, 0);
    if (!(l1 > 1e-8)) return null;
    const angle = 0.5 * Math.atan2(2 * b, a - c) * 180 / Math.PI;
    const e = S('ellipse', { cx: x, cy: -y, rx: 3 * Math.sqrt(l1), ry: 3 * Math.sqrt(l2), transform: `rotate(${-angle} ${x} ${-y})`, class: cls }, parent);
    if (stroke) e.setAttribute('stroke', stroke);
    return e;
  }

  const revealable = [];  // [element, time]: hidden while the slider is before the time
  function reveal(e, t) { if (e) revealable.push([e, t]); return e; }

  function drawNodes() {
    for (const n of data.nodes) {
      reveal(ellipse(n.p[0], n.p[1], n.cov[0], n.cov[1], n.cov[4], 'ellipse', G.ellipses), n.t);
      const c = S('circle', { cx: n.p[0], cy: -n.p[1], class: 'node', fill: colourOf(n.c), 'data-node': n.id }, G.nodes);
      S('title', {}, c).textContent = `node ${n.id} · ${nameOf(n.c)}`;
      n.el = reveal(c, n.t);
    }
  }

  function drawEdges() {
    for (const [from, to, kind] of data.edges) {
      const a = nodeById.get(from), b = nodeById.get(to);
      if (!a || !b) continue;
      const e = S('line', { x1: a.p[0], y1: -a.p[1], x2: b.p[0], y2: -b.p[1], class: kind ? 'loop' : 'edge' }, kind ? G.loops : G.edges);
      reveal(e, Math.max(a.t, b.t));
    }
  }

  // TR colours by status (as map.png draws them).
  function trStyle(t) {
    if (t.status === 'rejected') return { colour: '#a0a0a0', dashed: true, text: 'gap rejected' };
    if (t.status === 'unreachable') return { colour: '#8e44ad', dashed: true, text: 'unreachable' };
    if (t.status === 'candidate') return { colour: '#d4a017', dashed: true, text: 'candidate (not verified)' };
    if (t.visited) return { colour: '#008c00', dashed: false, text: t.loop_closed ? 'verified, closed as a loop' : 'verified, crossed' };
    return { colour: '#e67800', dashed: false, text: 'verified, not crossed' };
  }

  function drawTrs() {
    for (const t of data.trs) {
      const st = trStyle(t);
      const g = reveal(S('g', {}, G.trs), t.t);
      const [a, b] = t.ends;
      ellipse(t.mid[0], t.mid[1], t.cov[0], t.cov[1], t.cov[3], 'tr-ellipse', g, st.colour);
      const line = { x1: a[0], y1: -a[1], x2: b[0], y2: -b[1] };
      S('line', Object.assign({ class: 'tr-hit', 'data-tr': t.id }, line), g);
      t.el = S('line', Object.assign({ class: 'tr' + (st.dashed ? ' dashed' : ''), stroke: st.colour }, line), g);
      const label = S('text', { x: t.mid[0], y: -t.mid[1], dx: 0, class: 'tr-label', fill: st.colour }, g);
      label.textContent = 'TR' + t.id;
      t.label = label;
    }
  }

  function drawLabels() {
    for (const c of data.constructs) {
      const pts = c.nodes.map((id) => nodeById.get(id)).filter(Boolean);
      if (!pts.length) continue;
      const x = pts.reduce((s, n) => s + n.p[0], 0) / pts.length, y = pts.reduce((s, n) => s + n.p[1], 0) / pts.length;
      const g = reveal(S('g', {}, G.labels), c.t);
      S('text', { x, y: -y, 'text-anchor': 'middle', class: 'label' }, g).textContent = c.name;
      c.sub = S('text', { x, y: -y, 'text-anchor': 'middle', class: 'label-sub' }, g);
      c.sub.textContent = c.label;
      c.labelAt = [x, y];
    }
  }

  function pathD(poses) { return poses.map((p, i) => (i ? 'L' : 'M') + p[1] + ' ' + (-p[2])).join(''); }

  function drawPaths() {
    if (data.trajectory.length > 1) S('path', { d: pathD(data.trajectory), class: 'path' }, G.path);
    if (data.ground_truth.length > 1) S('path', { d: pathD(data.ground_truth), class: 'gt-path' }, G.gt);
    const robot = S('g', { id: 'robot' }, G.robot);
    S('path', { d: 'M 12 0 L -7 8 L -3 0 L -7 -8 Z', class: 'body' }, robot);
    if (data.ground_truth.length) {
      const gt = S('g', { id: 'robot-gt' }, G.gt);
      S('path', { d: 'M 12 0 L -7 8 L -3 0 L -7 -8 Z', class: 'body' }, gt);
    }
  }

  // ---- view: pan and zoom ----
  const view = { s: 40, tx: 0, ty: 0 };
  function extent() {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const grow = (x, y) => { x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y); };
    for (const n of data.nodes) grow(n.p[0], n.p[1]);
    for (const t of data.trs) for (const e of t.ends) grow(e[0], e[1]);
    if (data.grid) { grow(data.grid.x, data.grid.y); grow(data.grid.x + data.grid.w, data.grid.y + data.grid.h); }
    for (const p of data.ground_truth) grow(p[1], p[2]);
    if (!(x1 >= x0)) { x0 = y0 = -5; x1 = y1 = 5; }
    return { x0: x0 - 0.5, y0: y0 - 0.5, x1: x1 + 0.5, y1: y1 + 0.5 };
  }
  function fit() {
    const r = svg.getBoundingClientRect(), e = extent();
    const w = Math.max(r.width, 100), h = Math.max(r.height, 100);
    view.s = 0.95 * Math.min(w / (e.x1 - e.x0), h / (e.y1 - e.y0));
    view.tx = w / 2 - view.s * (e.x0 + e.x1) / 2;
    view.ty = h / 2 + view.s * (e.y0 + e.y1) / 2;
    apply();
  }
  function apply() {
    world.setAttribute('transform', `translate(${view.tx} ${view.ty}) scale(${view.s})`);
    svg.style.setProperty('--px', String(1 / view.s));
    // Zoomed far out, names would cover the map: construct names below 8 px/m, TR names below 14.
    svg.classList.toggle('far', view.s < 8);
    svg.classList.toggle('mid', view.s < 14);
    for (const t of data.trs) if (t.label) t.label.setAttribute('dx', String(8 / view.s));
    for (const c of data.constructs) if (c.sub) c.sub.setAttribute('dy', String(15 / view.s));
    drawScale();
    placeRobots();
  }
  function zoomAt(px, py, factor) {
    const s = Math.min(Math.max(view.s * factor, 0.5), 2000);
    const k = s / view.s;
    view.tx = px - (px - view.tx) * k;
    view.ty = py - (py - view.ty) * k;
    view.s = s;
    apply();
  }
  function drawScale() {
    const target = 120 / view.s;  // metres in about 120 px
    const p = Math.pow(10, Math.floor(Math.log10(target)));
    const m = [1, 2, 5, 10].map((k) => k * p).filter((v) => v <= target).pop() || p;
    byId('scale-line').style.width = (m * view.s) + 'px';
    byId('scale-text').textContent = m >= 1 ? m + ' m' : (m * 100).toFixed(0) + ' cm';
  }
  function wirePanZoom() {
    svg.addEventListener('wheel', (e) => {
      e.preventDefault();
      const r = svg.getBoundingClientRect();
      zoomAt(e.clientX - r.left, e.clientY - r.top, Math.exp(-e.deltaY * 0.0015));
    }, { passive: false });
    let drag = null;
    svg.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      drag = { x: e.clientX, y: e.clientY, tx: view.tx, ty: view.ty, moved: false };
    });
    window.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      if (!drag.moved && Math.hypot(dx, dy) < 4) return;
      drag.moved = true;
      svg.classList.add('dragging');
      view.tx = drag.tx + dx;
      view.ty = drag.ty + dy;
      apply();
    });
    window.addEventListener('pointerup', (e) => {
      const d = drag;
      drag = null;
      svg.classList.remove('dragging');
      if (d && !d.moved) pick(document.elementFromPoint(e.clientX, e.clientY));
    });
    const centre = (f) => { const r = svg.getBoundingClientRect(); zoomAt(r.width / 2, r.height / 2, f); };
    byId('zoom-in').addEventListener('click', () => centre(1.5));
    byId('zoom-out').addEventListener('click', () => centre(1 / 1.5));
    byId('zoom-fit').addEventListener('click', fit);
    window.addEventListener('resize', fit);
  }

  // ---- the side panel ----
  const details = byId('details');
  let selected = null;
  function select(el) {
    if (selected) selected.classList.remove('sel');
    selected = el;
    if (el) el.classList.add('sel');
  }
  function pick(target) {
    const hit = target && target.closest ? target.closest('[data-node], [data-tr]') : null;
    if (!hit) return;
    if (hit.hasAttribute('data-node')) showNode(Number(hit.getAttribute('data-node')));
    else showTr(Number(hit.getAttribute('data-tr')));
  }
  // An image of the map: decoded only now, when a panel shows it.
  function imageSrc(index) {
    if (index < 0) return '';
    if (!data.embedded) return data.images[index];
    const store = byId('img-' + index);
    return store ? 'data:image/jpeg;base64,' + store.textContent.trim() : '';
  }
  function probabilities(parent, probs) {
    if (!probs || !probs.length) return;
    const box = H('div', { class: 'probs' }, parent);
    const best = probs.indexOf(Math.max(...probs));
    probs.forEach((p, i) => {
      const cls = i === best ? ' win' : '';
      H('span', { class: 'name' + cls }, box, data.classes[i] || 'class ' + i);
      H('i', { style: `width:${(100 * p).toFixed(1)}%` }, H('span', { class: 'bar' + cls }, box));
      H('span', { class: 'v' + cls }, box, p.toFixed(2));
    });
  }
  // A view: the picture (a click enlarges it), its label and its class probabilities.
  function figure(parent, index, caption, right, probs, compact) {
    const fig = H('figure', { class: 'view' + (compact ? ' compact' : '') }, parent);
    const img = H('img', { alt: caption, decoding: 'async', title: (index >= 0 ? data.images[index] + ' · ' : '') + 'click to enlarge' }, fig);
    img.src = imageSrc(index);
    img.addEventListener('click', () => fig.classList.toggle('big'));
    const cap = H('figcaption', {}, fig);
    H('b', {}, cap, caption);
    H('span', {}, cap, right || '');
    if (compact) compactProbabilities(fig, probs); else probabilities(fig, probs);
    return fig;
  }
  // Class probabilities for a narrow column: a name and value line over a thin bar per class.
  function compactProbabilities(parent, probs) {
    if (!probs || !probs.length) return;
    const box = H('div', { class: 'cprobs' }, parent);
    const best = probs.indexOf(Math.max(...probs));
    probs.forEach((p, i) => {
      const row = H('div', { class: i === best ? 'win' : '' }, box);
      const line = H('div', { class: 'line' }, row);
      H('span', {}, line, data.classes[i] || 'class ' + i);
      H('span', {}, line, p.toFixed(2));
      H('i', { style: `width:${(100 * p).toFixed(1)}%` }, H('div', { class: 'bar' }, row));
    });
  }
  function kv(parent, rows) {
    const t = H('table', { class: 'kv' }, parent);
    for (const [k, v] of rows) {
      const tr = H('tr', {}, t);
      H('td', {}, tr, k);
      const td = H('td', {}, tr);
      if (v instanceof Node) td.appendChild(v); else td.textContent = v;
    }
    return t;
  }
  function chip(text, colour) {
    const c = H('span', { class: 'chip' }, null, text);
    c.style.background = colour;
    return c;
  }
  function nodeLinks(ids) {
    const span = H('span');
    ids.forEach((id, i) => {
      if (i) span.appendChild(document.createTextNode(', '));
      const a = H('a', { class: 'ref' }, span, String(id));
      a.addEventListener('click', () => showNode(id));
    });
    return span;
  }
  function covarianceTable(parent, cov) {
    const t = H('table', { class: 'cov' }, parent);
    for (let r = 0; r < 3; ++r) {
      const tr = H('tr', {}, t);
      for (let c = 0; c < 3; ++c) H('td', {}, tr, cov[3 * r + c].toExponential(2));
    }
  }
  function showNode(id) {
    const n = nodeById.get(id);
    if (!n) return;
    select(n.el);
    details.replaceChildren();
    const h = H('h3', {}, details, 'Node ' + n.id + ' ');
    const c = constructById.get(n.c);
    h.appendChild(chip(c ? `${c.name} · ${c.label}` : 'no construct', colourOf(n.c)));
    const sd = (v) => Math.sqrt(Math.max(v, 0));
    H('h4', {}, details, `Views (${n.views.length}): label, direction in the robot frame, class probabilities`);
    const views = H('div', { class: 'views three' }, details);
    for (const v of n.views) figure(views, v.img, v.label || 'not classified', deg(v.yaw), v.probs, true);
    H('h4', {}, details, 'Pose and uncertainty');
    kv(details, [
      ['pose (x, y, yaw)', `${f3(n.p[0])} m, ${f3(n.p[1])} m, ${deg(n.p[2])}`],
      ['odometry pose', `${f3(n.o[0])} m, ${f3(n.o[1])} m, ${deg(n.o[2])}`],
      ['σ x, y, yaw', `${f3(sd(n.cov[0]))} m, ${f3(sd(n.cov[4]))} m, ${deg(sd(n.cov[8]))}`],
      ['time', f2(n.t) + ' s'],
    ]);
    H('h4', {}, details, 'Covariance (x, y, yaw; m, rad)');
    covarianceTable(details, n.cov);
    H('h4', {}, details, 'Node class probabilities (mean of its views)');
    probabilities(details, n.probs);
  }
  function showTr(id) {
    const t = data.trs.find((x) => x.id === id);
    if (!t) return;
    select(t.el);
    details.replaceChildren();
    const st = trStyle(t);
    const h = H('h3', {}, details, 'TR' + t.id + ' ');
    h.appendChild(chip(st.text, st.colour + '33'));
    kv(details, [
      ['status', t.status + (t.visited ? ', visited' : '')],
      ['constructs', `${nameOf(t.constructs[0])} ↔ ${nameOf(t.constructs[1])}`],
      ['width', f2(t.width) + ' m'],
      ['wall depth', t.depth > 0 ? f2(t.depth) + ' m' : 'not measured'],
      ['midpoint', `${f3(t.mid[0])} m, ${f3(t.mid[1])} m`],
      ['σ midpoint', `${f3(Math.sqrt(t.cov[0]))} m, ${f3(Math.sqrt(t.cov[3]))} m`],
      ['loop closure', t.loop_closed ? 'closed, image similarity ' + f3(t.loop_similarity) : 'no'],
      ['seen from nodes', nodeLinks(t.seen_from)],
      ['closest node', t.closest >= 0 ? nodeLinks([t.closest]) : 'none'],
    ]);
    const views = H('div', { class: 'views' }, details);
    if (t.ver_img >= 0) { H('h4', {}, views, 'Verification image'); figure(views, t.ver_img, 'verification', '', t.ver_probs); }
    if (t.far_img >= 0) { H('h4', {}, views, 'Far side (after crossing, turned back)'); figure(views, t.far_img, 'far side', '', null); }
    if (t.ver_img < 0 && t.far_img < 0) H('p', { class: 'hint' }, details, 'No images kept for this TR.');
  }

  // ---- layer toggles and legend ----
  function buildLayers() {
    const box = byId('layers');
    for (const lv of LEVELS) {
      if (lv.key === 'truth' && !data.ground_truth.length) continue;
      const label = H('label', {}, box);
      const cb = H('input', { type: 'checkbox', id: 'layer-toggle-' + lv.key }, label);
      cb.checked = !lv.off;
      H('span', {}, label, lv.title);
      H('small', {}, label, lv.what);
      const set = () => { for (const g of lv.groups) G[g].classList.toggle('hidden', !cb.checked); };
      cb.addEventListener('change', set);
      set();
    }
  }
  function legendItem(list, draw, text) {
    const li = H('li', {}, list);
    const s = S('svg', { width: 26, height: 14, viewBox: '0 0 26 14' }, li);
    draw(s);
    H('span', {}, li, text);
  }
  function buildLegend() {
    const list = H('ul', {}, byId('legend'));
    const labels = [...new Map(data.constructs.map((c) => [c.label, c.colour])).entries()];
    for (const [label, colour] of labels) {
      legendItem(list, (s) => S('circle', { cx: 13, cy: 7, r: 5, fill: colour, stroke: '#243040' }, s), 'node in a ' + label);
    }
    const line = (colour, dash, width) => (s) => S('line', { x1: 2, y1: 7, x2: 24, y2: 7, stroke: colour, 'stroke-width': width || 3, 'stroke-dasharray': dash || '' }, s);
    legendItem(list, line('#008c00'), 'TR crossed / loop');
    legendItem(list, line('#e67800'), 'TR not crossed');
    legendItem(list, line('#a0a0a0', '4 3'), 'gap rejected');
    legendItem(list, line('#6c7480', '', 1.5), 'odometry edge');
    legendItem(list, line('#dc0000', '5 3', 2), 'loop edge');
    legendItem(list, line('#2f6fdb', '', 1.5), 'estimated path');
    if (data.ground_truth.length) legendItem(list, line('#8a2be2', '3 2', 1.5), 'true path');
    legendItem(list, (s) => S('ellipse', { cx: 13, cy: 7, rx: 10, ry: 5, fill: 'rgba(47,111,219,.08)', stroke: 'rgba(47,111,219,.55)' }, s), '3σ covariance');
    legendItem(list, (s) => S('path', { d: 'M 22 7 L 6 1 L 9 7 L 6 13 Z', fill: '#ffcc00', stroke: '#1d2430' }, s), 'robot at the time');
    if (data.grid) {
      legendItem(list, (s) => S('rect', { x: 2, y: 2, width: 22, height: 10, fill: '#2d2d2d' }, s), 'wall (grid)');
      legendItem(list, (s) => S('rect', { x: 2, y: 2, width: 22, height: 10, fill: '#cdcdcd', stroke: '#999' }, s), 'never seen');
    }
  }
  function buildFacts() {
    const s = data.summary, box = byId('facts');
    const fact = (k, v) => { if (v === undefined || v === null || v === '') return; const e = H('span', {}, box, k + ' '); H('b', {}, e, String(v)); };
    fact('world', s.world);
    fact('seed', s.seed);
    fact('ended', s.terminated);
    if (s.coverage !== undefined) fact('coverage', (100 * s.coverage).toFixed(1) + ' %');
    if (s.path_length_m !== undefined) fact('path', s.path_length_m.toFixed(1) + ' m');
    fact('constructs', data.constructs.length);
    fact('nodes', data.nodes.length);
    fact('TRs', data.trs.filter((t) => t.status === 'verified').length + ' verified');
    fact('loops', data.edges.filter((e) => e[2]).length);
    if (s.ate_after_m !== undefined) fact('ATE', s.ate_after_m.toFixed(3) + ' m');
    if (s.grid_agreement !== undefined) fact('grid agreement', (100 * s.grid_agreement).toFixed(1) + ' %');
    if (data.note) fact('images', data.note);
  }

  // ---- time: replaying the exploration ----
  const traj = data.trajectory, gt = data.ground_truth;
  let t0 = Infinity, t1 = -Infinity;
  for (const t of [...traj.map((p) => p[0]), ...gt.map((p) => p[0]), ...data.nodes.map((n) => n.t)]) { t0 = Math.min(t0, t); t1 = Math.max(t1, t); }
  if (!(t1 >= t0)) t0 = t1 = 0;
  let now = t1;
  // The pose at time t on a [t, x, y, yaw] list, interpolated (yaw along the shorter turn).
  function poseAt(poses, t) {
    if (!poses.length) return null;
    if (t <= poses[0][0]) return poses[0].slice(1);
    if (t >= poses[poses.length - 1][0]) return poses[poses.length - 1].slice(1);
    let lo = 0, hi = poses.length - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (poses[mid][0] <= t) lo = mid; else hi = mid; }
    const a = poses[lo], b = poses[hi], k = (t - a[0]) / Math.max(b[0] - a[0], 1e-9);
    let dyaw = b[3] - a[3];
    dyaw -= 2 * Math.PI * Math.round(dyaw / (2 * Math.PI));
    return [a[1] + k * (b[1] - a[1]), a[2] + k * (b[2] - a[2]), a[3] + k * dyaw];
  }
  function placeMarker(el, p) {
    if (!el) return;
    if (!p) { el.classList.add('hidden'); return; }
    el.setAttribute('transform', `translate(${p[0]} ${-p[1]}) rotate(${-p[2] * 180 / Math.PI}) scale(${1 / view.s})`);
    el.setAttribute('data-x', p[0].toFixed(3));
    el.setAttribute('data-y', p[1].toFixed(3));
  }
  function placeRobots() {
    placeMarker(byId('robot'), poseAt(traj, now));
    placeMarker(byId('robot-gt'), poseAt(gt, now));
  }
  function setTime(t) {
    now = Math.min(Math.max(t, t0), t1);
    let shown = 0;
    for (const [e, te] of revealable) {
      const hide = te > now + 1e-6;
      if (e.classList.contains('hidden') !== hide) e.classList.toggle('hidden', hide);
    }
    for (const n of data.nodes) if (n.t <= now + 1e-6) ++shown;
    byId('time').value = String(now);
    byId('time-label').textContent = `t = ${now.toFixed(1)} s of ${t1.toFixed(1)} s · ${shown} of ${data.nodes.length} nodes`;
    placeRobots();
  }
  function wireTime() {
    const slider = byId('time');
    slider.min = String(t0);
    slider.max = String(t1);
    slider.step = 'any';
    slider.addEventListener('input', () => { stop(); setTime(Number(slider.value)); });
    let playing = null;
    const button = byId('play');
    function stop() { if (playing) cancelAnimationFrame(playing); playing = null; button.innerHTML = '&#9654;'; }
    function frame(last) {
      playing = requestAnimationFrame((ts) => {
        const dt = last === null ? 0 : (ts - last) / 1000;
        setTime(now + dt * Math.max(t1 - t0, 1) / 30);  // the whole run in 30 s
        if (now >= t1) stop(); else frame(ts);
      });
    }
    button.addEventListener('click', () => {
      if (playing) { stop(); return; }
      if (now >= t1) setTime(t0);
      button.innerHTML = '&#10074;&#10074;';
      frame(null);
    });
  }

  drawGrid();
  drawNodes();
  drawEdges();
  drawTrs();
  drawLabels();
  drawPaths();
  buildLayers();
  buildLegend();
  buildFacts();
  wirePanZoom();
  wireTime();
  fit();
  setTime(t1);
  performance.mark('semex-map-drawn');
  // For tests and scripts: where a node or the robot is on the screen.
  window.semexViewer = {
    nodeScreenPoint(id) { const n = nodeById.get(id); const r = svg.getBoundingClientRect(); return n ? [r.left + view.tx + view.s * n.p[0], r.top + view.ty - view.s * n.p[1]] : null; },
    setTime, showNode, showTr, fit,
    timeRange: [t0, t1],
  };
})();
