// Loads a semex bench report.html in headless Chromium and checks what a reader sees: the page
// loads from the file alone, every table and plot is shown, every map picture decodes, and
// the console stays free of errors. Usage: node check_report.mjs REPORT.html
import { chromium } from 'playwright-core';

const file = process.argv[2];
if (!file) {
  console.error('usage: node check_report.mjs REPORT.html');
  process.exit(2);
}
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: ['--no-sandbox', '--disable-dev-shm-usage', '--disable-gpu'] });
const failures = [];
try {
  const page = await browser.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const requests = [];
  page.on('request', (r) => { if (!r.url().startsWith('file:') && !r.url().startsWith('data:')) requests.push(r.url()); });
  const url = 'file://' + (file.startsWith('/') ? file : process.cwd() + '/' + file);
  const response = await page.goto(url, { waitUntil: 'load' });
  if (!response || !response.ok()) failures.push('page did not load: ' + url);
  for (const id of ['ratios', 'methods', 'loops', 'bounds', 'runs']) {
    const table = page.locator('table#' + id);
    if ((await table.count()) !== 1 || !(await table.isVisible())) { failures.push('table #' + id + ' not shown'); continue; }
    const rows = await table.locator('tr').count();
    if (rows < 2) failures.push('table #' + id + ' has no rows');
  }
  const plots = page.locator('figure.plot svg');
  const nplots = await plots.count();
  if (nplots < 4) failures.push('only ' + nplots + ' plots');
  for (let i = 0; i < nplots; ++i) {
    const box = await plots.nth(i).boundingBox();
    if (!box || box.width < 100 || box.height < 100) failures.push('plot ' + i + ' not drawn');
  }
  const maps = await page.$$eval('img.map', (imgs) => imgs.map((im) => [im.complete, im.naturalWidth]));
  if (maps.length === 0) failures.push('no map pictures');
  maps.forEach(([complete, w], i) => { if (!complete || w === 0) failures.push('map picture ' + i + ' does not decode'); });
  const unseen = await page.$$eval('img.coverage', (imgs) => imgs.map((im) => [im.complete, im.naturalWidth]));
  if (unseen.length === 0) failures.push('no coverage pictures');
  unseen.forEach(([complete, w], i) => { if (!complete || w === 0) failures.push('coverage picture ' + i + ' does not decode'); });
  if (errors.length) failures.push('console errors: ' + errors.join(' | '));
  if (requests.length) failures.push('network requests: ' + requests.join(' '));
  console.log(`report: ${nplots} plots, ${maps.length} maps, ${unseen.length} coverage pictures, tables ok: ${failures.length === 0}`);
} finally {
  await browser.close();
}
if (failures.length) {
  console.error(failures.join('\n'));
  process.exit(1);
}
