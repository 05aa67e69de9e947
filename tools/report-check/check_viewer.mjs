// Loads a semex viewer.html (semex view) in headless Chromium and checks what a user does with
// it: the page loads from the file alone (every request but the file and data URIs is blocked
// and counted), logs no console error, draws every node, shows a node's images when it is
// clicked, hides the layers it is told to, and moves the robot with the time slider. Prints
// the page's size and paint times as JSON.
// Usage: node check_viewer.mjs VIEWER.html [SCREENSHOT.png]
import { chromium } from 'playwright-core';
import { statSync } from 'node:fs';

const [file, screenshot] = process.argv.slice(2);
if (!file) {
  console.error('usage: node check_viewer.mjs VIEWER.html [SCREENSHOT.png]');
  process.exit(2);
}
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: ['--no-sandbox', '--disable-dev-shm-usage', '--disable-gpu'] });
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };
try {
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const blocked = [];
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:') || url.startsWith('data:')) return route.continue();
    blocked.push(url);
    return route.abort();
  });
  const url = 'file://' + (file.startsWith('/') ? file : process.cwd() + '/' + file);
  const response = await page.goto(url, { waitUntil: 'load' });
  check(response && response.ok(), 'page did not load: ' + url);
  // Paint times from the page's own clock (navigation start = 0); the first paint may be
  // recorded a frame after the load event.
  const timing = await page.evaluate(() => new Promise((resolve) => {
    const done = (paint) => {
      const drawn = performance.getEntriesByName('semex-map-drawn')[0];
      const nav = performance.getEntriesByType('navigation')[0];
      resolve({ first_contentful_paint_ms: paint, map_drawn_ms: drawn ? drawn.startTime : null, load_ms: nav ? nav.loadEventEnd : null });
    };
    const seen = performance.getEntriesByName('first-contentful-paint')[0];
    if (seen) return done(seen.startTime);
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) if (e.name === 'first-contentful-paint') done(e.startTime);
    }).observe({ type: 'paint', buffered: true });
    setTimeout(() => done(null), 5000);
  }));
  check(timing.map_drawn_ms !== null, 'the script did not finish drawing');

  const data = await page.evaluate(() => JSON.parse(document.getElementById('semex-data').textContent));
  const drawnNodes = await page.locator('#world circle.node').count();
  check(drawnNodes === data.nodes.length, `drew ${drawnNodes} of ${data.nodes.length} nodes`);
  check((await page.locator('#world [data-tr]').count()) === data.trs.length, 'not every TR drawn');
  if (data.grid) check((await page.locator('#layer-grid image').count()) === 1, 'no grid picture');

  // Click a node that is on top at its own place, as a user would; its panel shows its views.
  const target = await page.evaluate(() => {
    for (const n of JSON.parse(document.getElementById('semex-data').textContent).nodes) {
      if (!n.views.length) continue;
      const [x, y] = window.semexViewer.nodeScreenPoint(n.id);
      const hit = document.elementFromPoint(x, y);
      if (hit && hit.getAttribute('data-node') === String(n.id)) return { id: n.id, x, y, views: n.views.length };
    }
    return null;
  });
  check(target !== null, 'no node can be clicked');
  let shownImages = 0;
  if (target) {
    await page.mouse.click(target.x, target.y);
    const heading = await page.locator('#details h3').first().textContent().catch(() => '');
    check(heading.startsWith('Node ' + target.id + ' '), `clicking node ${target.id} showed "${heading}"`);
    const imgs = page.locator('#details figure.view img');
    await page.waitForFunction(() => [...document.querySelectorAll('#details figure.view img')].every((im) => im.complete), null, { timeout: 10000 }).catch(() => {});
    const sizes = await imgs.evaluateAll((list) => list.map((im) => im.naturalWidth));
    shownImages = sizes.filter((w) => w > 0).length;
    check(sizes.length === target.views && shownImages === target.views, `node ${target.id}: ${shownImages} of ${target.views} views shown`);
  }

  // A TR's panel, when the map has one.
  if (data.trs.length) {
    await page.evaluate((id) => window.semexViewer.showTr(id), data.trs[0].id);
    const heading = await page.locator('#details h3').first().textContent();
    check(heading.startsWith('TR' + data.trs[0].id), 'TR panel not shown');
  }

  // The time slider: at the start few nodes are shown and the robot stands elsewhere.
  const robotAt = () => page.evaluate(() => { const r = document.getElementById('robot').getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; });
  const slide = (fraction) => page.evaluate((f) => {
    const s = document.getElementById('time');
    s.value = String(Number(s.min) + f * (Number(s.max) - Number(s.min)));
    s.dispatchEvent(new Event('input', { bubbles: true }));
  }, fraction);
  const visibleNodes = () => page.evaluate(() => [...document.querySelectorAll('#world circle.node')].filter((c) => !c.classList.contains('hidden')).length);
  const atEnd = await robotAt();
  await slide(0);
  const atStart = await robotAt();
  const nodesAtStart = await visibleNodes();
  await slide(0.5);
  const atMiddle = await robotAt();
  const moved = Math.max(Math.hypot(atMiddle[0] - atStart[0], atMiddle[1] - atStart[1]), Math.hypot(atEnd[0] - atStart[0], atEnd[1] - atStart[1]));
  check(moved > 5, `the slider moved the robot by ${moved.toFixed(1)} px`);
  check(nodesAtStart < data.nodes.length, `at the start ${nodesAtStart} of ${data.nodes.length} nodes are shown`);

  // Layer toggles: the topological level off hides the nodes.
  await page.locator('#layer-toggle-topological').uncheck();
  check(!(await page.locator('#layer-nodes').isVisible()), 'the topological toggle does not hide the nodes');
  await page.locator('#layer-toggle-topological').check();

  await slide(1);
  if (target) await page.evaluate((id) => window.semexViewer.showNode(id), target.id);
  if (screenshot) await page.screenshot({ path: screenshot });
  check(errors.length === 0, 'console errors: ' + errors.join(' | '));
  check(blocked.length === 0, 'requests that would leave the file: ' + blocked.join(' '));
  console.log(JSON.stringify({ file, page_mb: +(statSync(file).size / (1 << 20)).toFixed(2), nodes: data.nodes.length, trs: data.trs.length,
    images: data.images.length, embedded: data.embedded, shown_images: shownImages, robot_moved_px: +moved.toFixed(1), ...timing }));
} finally {
  await browser.close();
}
if (failures.length) {
  console.error(failures.join('\n'));
  process.exit(1);
}
