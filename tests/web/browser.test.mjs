// Browser test of the front end against the real server, in Debian's headless Chromium
// driven by playwright-core (no browser download). Starts `porodem serve` on a free port
// with a fresh data folder and 2 workers, then: a bad value shows the API's error at its
// field; the new-job form leads with the table's primary fields (the rest collapsed, with
// their count of changed fields; presets fill it); a tiny job submitted through its leading
// fields only reaches 100 %; the curve plot and the crack
// viewer really drew (canvas pixels), the macro-crack of the breaks over it; a wet job shows the fluid figures; a 3 x 2
// study built from a range shows its six jobs and Fig. 10; /api/docs shows every operationId
// with its examples; a running job is cancelled from the dashboard; a purged job shows as purged; the first
// paint of a finished job's page is timed; 100,000 particles are drawn and timed.
//   node tests/web/browser.test.mjs <path to porodem> <output folder>
// Screenshots, the server log and results.json go to the output folder.
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, rmSync, createWriteStream, writeFileSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const [binary, outArg] = process.argv.slice(2);
const out = resolve(outArg || join(here, '../../build/test-output/web'));
const chromiumPath = process.env.PORODEM_CHROMIUM || '/usr/bin/chromium';
const results = { screenshots: [], steps: [] };
let passed = 0, failed = 0, skipped = 0;

// A step that cannot run in this build (the pore fluid not there yet) says so and counts as
// skipped, never as passed.
class Skip extends Error {}

function die(message) {
  console.error(`web.browser: ${message}`);
  console.log('0 passed, 1 failed');
  process.exit(1);
}

if (!binary || !existsSync(binary)) die(`the porodem binary was not found (argument: ${binary}). Usage: node browser.test.mjs <porodem> <output folder>`);
if (!existsSync(chromiumPath)) die(`Chromium was not found at ${chromiumPath}. Install Debian's package: apt-get install -y chromium (cmake/setup.sh --tests does), or set PORODEM_CHROMIUM.`);
const pwEntry = join(here, '../../web/node_modules/playwright-core/index.mjs');
if (!existsSync(pwEntry)) die(`playwright-core is not installed in web/node_modules: build the project first (cmake --build runs npm ci in web/).`);
const { chromium } = await import(pathToFileURL(pwEntry).href);
mkdirSync(out, { recursive: true });
for (const f of readdirSync(out)) if (/^failure-\d+\.png$/.test(f)) rmSync(join(out, f));

const guard = setTimeout(() => { console.error('web.browser: overall time limit (18 min) reached'); finish(1); }, 18 * 60 * 1000);

async function step(name, fn) {
  const t0 = Date.now();
  try {
    const info = await fn();
    passed++;
    results.steps.push({ name, ok: true, seconds: (Date.now() - t0) / 1000, ...(info || {}) });
    console.log(`ok ${passed + failed + skipped} - ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)${info ? ' ' + JSON.stringify(info) : ''}`);
    return info;
  } catch (e) {
    if (e instanceof Skip) {
      skipped++;
      results.steps.push({ name, ok: null, skipped: e.message });
      console.log(`ok ${passed + failed + skipped} - ${name} # SKIP ${e.message}`);
      return null;
    }
    failed++;
    results.steps.push({ name, ok: false, error: String(e && e.stack || e) });
    console.log(`not ok ${passed + failed + skipped} - ${name}\n  ${String(e && e.message || e).split('\n').join('\n  ')}`);
    try { await page.screenshot({ path: join(out, `failure-${passed + failed}.png`), fullPage: true }); } catch { /* the page may be gone */ }
    return null;
  }
}

function check(cond, message) { if (!cond) throw new Error(message); }

async function freePort() {
  return new Promise((res, rej) => {
    const s = createServer();
    s.once('error', rej);
    s.listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => res(p)); });
  });
}

// --- the server --------------------------------------------------------------------------
const port = await freePort();
const dataDir = mkdtempSync(join(tmpdir(), 'porodem-web-test-'));
const base = `http://127.0.0.1:${port}`;
const log = createWriteStream(join(out, 'server.log'));
const server = spawn(binary, ['serve', '--port', String(port), '--data', dataDir, '--workers', '2'], { stdio: ['ignore', 'pipe', 'pipe'] });
server.stdout.pipe(log); server.stderr.pipe(log);
let serverExit = null;
server.on('exit', (code, sig) => { serverExit = `exit code ${code}, signal ${sig}`; });

async function api(method, path, body) {
  const res = await fetch(base + path, { method, headers: { 'Content-Type': 'application/json' }, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await res.text();
  let json = null;
  try { json = JSON.parse(text); } catch { /* not JSON */ }
  return { status: res.status, json, text };
}

async function waitJob(id, seconds) {
  const t0 = Date.now();
  for (;;) {
    const r = await api('GET', `/api/v1/jobs/${id}`);
    if (r.json && ['succeeded', 'failed', 'cancelled'].includes(r.json.status)) return r.json;
    if (Date.now() - t0 > seconds * 1000) throw new Error(`job ${id} still ${r.json?.status} after ${seconds} s`);
    await new Promise((res) => setTimeout(res, 250));
  }
}

let context, page, userDataDir = null;

async function finish(code) {
  clearTimeout(guard);
  try { if (context) await context.close(); } catch { /* already closed */ }
  if (server.exitCode === null) server.kill('SIGTERM');
  await new Promise((res) => { if (server.exitCode !== null) res(); else { server.once('exit', res); setTimeout(res, 5000); } });
  if (server.exitCode === null) server.kill('SIGKILL');
  rmSync(dataDir, { recursive: true, force: true });
  if (userDataDir) rmSync(userDataDir, { recursive: true, force: true });
  writeFileSync(join(out, 'results.json'), JSON.stringify(results, null, 2));
  console.log(`screenshots and results.json in ${out}`);
  console.log(`${passed} passed, ${failed} failed${skipped ? `, ${skipped} skipped` : ''}`);
  process.exit(code ?? (failed ? 1 : 0));
}

await step('server starts and answers /healthz', async () => {
  const t0 = Date.now();
  for (;;) {
    if (serverExit) throw new Error(`porodem serve stopped (${serverExit}); see ${join(out, 'server.log')}`);
    try { const r = await fetch(`${base}/healthz`); if (r.ok) break; } catch { /* not up yet */ }
    if (Date.now() - t0 > 60000) throw new Error('no answer on /healthz within 60 s');
    await new Promise((res) => setTimeout(res, 200));
  }
  const index = await fetch(`${base}/`);
  check(index.ok && (await index.text()).includes('assets/app.js'), 'GET / does not serve the front end (web/dist/index.html)');
  return { port };
});
if (failed) await finish(1);

// --- the browser -------------------------------------------------------------------------
userDataDir = mkdtempSync(join(tmpdir(), 'porodem-chromium-'));
context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  viewport: { width: 1400, height: 1000 },
});
page = context.pages()[0] || await context.newPage();
// The front end and the API reference load nothing from the internet: any request that
// leaves 127.0.0.1 is refused and fails the test (checked at the end and on /api/docs).
const offsite = [];
await context.route('**/*', (route) => {
  const url = new URL(route.request().url());
  if (url.hostname === '127.0.0.1' || url.protocol === 'data:' || url.protocol === 'blob:') return route.continue();
  offsite.push(url.href);
  return route.abort();
});
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(e.message));
// Refusals the test provokes (400) show as console errors of the resource load; only
// script errors and other console errors count.
page.on('console', (m) => { if (m.type() === 'error' && !/status of 400/.test(m.text())) pageErrors.push(m.text()); });

async function shot(name, opts = {}) {
  const path = join(out, `${name}.png`);
  await page.screenshot({ path, fullPage: true, ...opts });
  results.screenshots.push(path);
}

// Pixel statistics of a canvas: drawn (non-white, non-transparent) pixels and, per wanted
// colour, the pixels within a tolerance of it.
async function canvasPixels(selector, colors = {}) {
  return page.$eval(selector, (c, colors) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const want = Object.entries(colors).map(([k, hex]) => [k, parseInt(hex.slice(1, 3), 16), parseInt(hex.slice(3, 5), 16), parseInt(hex.slice(5, 7), 16)]);
    const counts = Object.fromEntries(want.map(([k]) => [k, 0]));
    let drawn = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i + 3] < 20) continue;
      if (d[i] < 240 || d[i + 1] < 240 || d[i + 2] < 240) drawn++;
      for (const [k, r, g, b] of want) if (Math.abs(d[i] - r) < 28 && Math.abs(d[i + 1] - g) < 28 && Math.abs(d[i + 2] - b) < 28) counts[k]++;
    }
    return { width: c.width, height: c.height, drawn, ...counts };
  }, colors);
}

const STRESS_BLUE = '#1f4e9c';
const ROLE = { weak: '#e377c2', top: '#2f6fdb', bottom: '#2ca02c', other: '#b8b8b8', broken: '#e00000', macro: '#7a0000' };

await step('dashboard renders with its empty state', async () => {
  await page.goto(`${base}/#/`);
  await page.waitForSelector('#jobs-table');
  await page.getByText('No jobs yet').waitFor({ timeout: 10000 });
  await shot('dashboard-empty');
});

await step('a bad value shows the API error at its field', async () => {
  await page.goto(`${base}/#/jobs/new`);
  await page.waitForSelector('#job-width_mm');
  check((await page.inputValue('#job-width_mm')) === '50', 'width_mm does not show the paper default 50');
  check((await page.textContent('label[for="job-width_mm"]')).includes('mm'), 'the width_mm label shows no unit');
  await page.fill('#job-width_mm', '0.5');
  await page.click('#job-submit');
  await page.waitForFunction(() => document.querySelector('#job-width_mm-error')?.textContent.length > 0, null, { timeout: 10000 });
  const msg = await page.textContent('#job-width_mm-error');
  check(/width_mm/.test(msg), `the error at width_mm does not name the field: "${msg}"`);
  check((await page.getAttribute('#job-width_mm', 'aria-invalid')) === 'true', 'width_mm is not marked invalid');
  check(/#\/jobs\/new$/.test(page.url()), 'a refused job left the form');
  await shot('new-job-error');
  return { message: msg };
});

let dryId = null;
await step('the new-job form leads with the question; the rest is collapsed; presets fill it', async () => {
  await page.goto(`${base}/#/jobs/new`);
  await page.waitForSelector('#job-width_mm');
  const lead = await page.$$eval('fieldset.lead-fields [data-field]', (els) => els.map((e) => e.dataset.field));
  const table = (await api('GET', '/api/v1/parameters')).json.fields;
  const want = table.filter((f) => f.primary > 0).sort((a, b) => a.primary - b.primary).map((f) => f.name);
  check(JSON.stringify(lead) === JSON.stringify(want), `leading fields ${lead} against the table's ${want}`);
  for (const f of ['saturation', 'liquid_viscosity_pa_s', 'strain_rate_per_s', 'boundary', 'seed', 'width_mm']) check(lead.includes(f), `${f} does not lead`);
  check(/The paper: /.test(await page.textContent('[data-field="strain_rate_per_s"] .hint')), 'strain_rate_per_s shows no paper value');
  const open = await page.$$eval('.param-fields details.group', (ds) => ds.filter((d) => d.open).length);
  check(open === 0, `${open} groups open at first`);
  const visible = await page.$$eval('.param-fields input, .param-fields select', (els) => els.filter((e) => e.checkVisibility()).length);
  check(visible === want.length, `${visible} inputs visible, not the ${want.length} leading ones`);
  await page.click('details[data-group="contact"] summary');
  await page.fill('#job-damping', '0.1');
  const count = await page.textContent('details[data-group="contact"] .count');
  check(/1 differs from the defaults/.test(count), `the contact group says "${count}"`);
  await page.click('button[data-preset="saturated_dynamic"]');
  check((await page.inputValue('#job-saturation')) === '1' && (await page.inputValue('#job-strain_rate_per_s')) === '1', 'the saturated dynamic preset did not fill the form');
  check((await page.inputValue('#job-damping')) === String(table.find((f) => f.name === 'damping').default), 'a preset kept a changed field');
  await page.goto(`${base}/#/`);  // leave the form, so that the next step builds it afresh
  return { lead, contact_count: count };
});

await step('a tiny job submitted through the form (leading fields only) reaches 100 %', async () => {
  await page.goto(`${base}/#/jobs/new`);
  await page.waitForSelector('#job-width_mm');
  for (const f of ['width_mm', 'height_mm', 'strain_rate_per_s']) check(await page.$(`fieldset.lead-fields #job-${f}`), `${f} is not a leading field`);
  await page.fill('#job-width_mm', '8');
  await page.fill('#job-height_mm', '8');
  await page.fill('#job-strain_rate_per_s', '1.0');
  await shot('new-job');
  await page.click('#job-submit');
  await page.waitForURL(/#\/jobs\/\d+$/, { timeout: 15000 });
  dryId = Number(/#\/jobs\/(\d+)$/.exec(page.url())[1]);
  const seen = new Set();
  const t0 = Date.now();
  for (;;) {
    const v = await page.getAttribute('.progress-line [role="progressbar"]', 'aria-valuenow').catch(() => null);
    if (v !== null) seen.add(Number(v));
    const status = await page.textContent('#job-status').catch(() => '');
    if (status === 'failed' || status === 'cancelled') throw new Error(`the job ${status}: ${await page.textContent('.job-head')}`);
    if (status === 'succeeded' && v === '100') break;
    if (Date.now() - t0 > 300000) throw new Error(`no 100 % within 300 s (seen ${[...seen].join(', ')})`);
    await page.waitForTimeout(150);
  }
  await page.waitForSelector('#summary');
  const ft = await page.textContent('#summary [data-key="tensile_strength_mpa"] dd');
  return { job: dryId, progress_seen: [...seen].sort((a, b) => a - b), tensile_strength: ft };
});

await step('the stress-strain plot drew its curve (canvas pixels)', async () => {
  check(dryId, 'no job');
  const sel = 'section[aria-labelledby="sec-stress-against-strain"] canvas';
  await page.waitForFunction((s) => {
    const c = document.querySelector(s); if (!c) return false;
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 20 && Math.abs(d[i] - 31) < 28 && Math.abs(d[i + 1] - 78) < 28 && Math.abs(d[i + 2] - 156) < 28) n++;
    return n > 50;
  }, sel, { timeout: 20000 });
  const px = await canvasPixels(sel, { curve: STRESS_BLUE });
  check(px.curve > 50, `the curve has only ${px.curve} pixels`);
  const broken = await canvasPixels('section[aria-labelledby="sec-broken-bonds-against-strain"] canvas', { all: '#c0392b' });
  return { stress_plot: px, broken_plot: broken };
});

await step('the crack viewer drew particles by role and redraws on magnification', async () => {
  await page.waitForSelector('canvas.specimen-canvas[data-painted]', { timeout: 20000 });
  await page.waitForFunction(() => !/loading/.test(document.querySelector('#snap-label')?.value || 'loading'), null, { timeout: 20000 });
  const sel = 'section[aria-labelledby="sec-crack-viewer"] canvas';
  const px = await canvasPixels(sel, ROLE);
  check(px.drawn > 1000, `the crack viewer drew only ${px.drawn} pixels`);
  check(px.other > 100 && px.top > 20 && px.bottom > 20, `roles not all drawn: ${JSON.stringify(px)}`);
  const label = await page.$eval('#snap-label', (o) => o.value);
  // The last snapshot: broken bonds, if the run broke any, must show in red (dark red where
  // they belong to the macro-crack, drawn over the red).
  await page.$eval('#snap-slider', (s) => { s.value = s.max; s.dispatchEvent(new Event('input')); });
  await page.waitForFunction(() => !/loading/.test(document.querySelector('#snap-label').value), null, { timeout: 20000 });
  await page.waitForTimeout(200);
  const lastLabel = await page.$eval('#snap-label', (o) => o.value);
  const brokenCount = Number((/([\d,]+) broken of/.exec(lastLabel) || [0, '0'])[1].replace(/,/g, ''));
  const last = await canvasPixels(sel, ROLE);
  if (brokenCount > 0) check(last.broken + last.macro > 5, `${brokenCount} broken bonds but ${last.broken} red and ${last.macro} dark red pixels`);
  const before = await page.$eval(sel, (c) => Number(c.dataset.painted));
  await page.fill('#magnification', '0');
  await page.waitForFunction(([s, n]) => Number(document.querySelector(s).dataset.painted) > n, [sel, before], { timeout: 5000 });
  // Figs. 5, 6: the bond network and the broken bonds over the non-deformed specimen.
  await page.check('#show-bonds');
  await page.uncheck('#show-particles');
  await page.waitForTimeout(200);
  await page.locator(sel).screenshot({ path: join(out, 'crack-viewer-dry-bonds.png') });
  results.screenshots.push(join(out, 'crack-viewer-dry-bonds.png'));
  await page.uncheck('#show-bonds');
  await page.check('#show-particles');
  // Figs. 3, 4: the deformed specimen, displacements magnified 100 times.
  await page.fill('#magnification', '100');
  await page.$eval(sel, (c) => c.scrollIntoView());
  await page.waitForTimeout(200);
  await page.locator(sel).screenshot({ path: join(out, 'crack-viewer-dry.png') });
  results.screenshots.push(join(out, 'crack-viewer-dry.png'));
  return { peak: label, last: lastLabel, pixels_peak: px, pixels_last: last };
});

await step('the crack viewer draws the macro-crack of the breaks, with its legend and toggle', async () => {
  check(dryId, 'no job');
  const sel = 'section[aria-labelledby="sec-crack-viewer"] canvas';
  check(await page.$('#show-macro'), 'no macro-crack toggle (#show-macro)');
  check(/macro-crack/.test(await page.textContent('#macro-legend') || ''), 'no macro-crack swatch in the legend');
  await page.waitForFunction(() => document.querySelector('#show-macro')?.dataset.state !== 'loading', null, { timeout: 20000 });
  const state = await page.$eval('#show-macro', (c) => c.dataset.state);
  // What the viewer must draw on the last snapshot: the flagged bonds broken in it.
  const breaks = (await api('GET', `/api/v1/jobs/${dryId}/breaks`)).json;
  check(Array.isArray(breaks?.data?.macro_crack), 'the breaks of a new run carry no macro_crack');
  const macro = new Set(breaks.data.bond.filter((_, k) => breaks.data.macro_crack[k]));
  const list = (await api('GET', `/api/v1/jobs/${dryId}/snapshots`)).json.snapshots.sort((a, b) => a.strain - b.strain);
  const snap = (await api('GET', `/api/v1/jobs/${dryId}/snapshots/${list[list.length - 1].name}`)).json;
  const want = snap.bonds.intact.filter((v, k) => !v && macro.has(k)).length;
  check(state === (macro.size ? 'shown' : 'none'), `toggle state ${state} for ${macro.size} macro-crack bonds`);
  // The repaint after the breaks arrived may be a frame away.
  await page.waitForFunction(([s, w]) => Number(document.querySelector(s).dataset.macroDrawn) === w, [sel, want], { timeout: 5000 }).catch(() => {});
  const drawn = await page.$eval(sel, (c) => Number(c.dataset.macroDrawn));
  check(drawn === want, `the viewer drew ${drawn} macro-crack bonds, the last snapshot has ${want} broken`);
  const on = await canvasPixels(sel, ROLE);
  if (want > 0) check(on.macro > 5, `${want} macro-crack bonds but ${on.macro} dark red pixels`);
  const single = await page.textContent('#summary [data-key="single_macro_crack"] dd').catch(() => null);
  check(single === 'yes' || single === 'no', `the summary card single_macro_crack reads "${single}"`);
  if (!macro.size) return { state, macro_bonds: 0, single_macro_crack: single };
  // Off: the macro-crack's bonds go back to red, nothing dark red is drawn.
  const before = await page.$eval(sel, (c) => Number(c.dataset.painted));
  await page.uncheck('#show-macro');
  await page.waitForFunction(([s, n]) => Number(document.querySelector(s).dataset.painted) > n, [sel, before], { timeout: 5000 });
  const off = await canvasPixels(sel, ROLE);
  check(await page.$eval(sel, (c) => c.dataset.macroDrawn) === '0', 'macro-crack bonds drawn with #show-macro off');
  if (want > 0) check(off.macro < on.macro / 4 && off.broken > on.broken, `toggle off: ${JSON.stringify({ on, off })}`);
  await page.check('#show-macro');
  await page.waitForTimeout(200);
  await page.locator(sel).screenshot({ path: join(out, 'crack-viewer-dry-macro.png') });
  results.screenshots.push(join(out, 'crack-viewer-dry-macro.png'));
  return { state, macro_bonds: macro.size, drawn_last: drawn, pixels_on: on.macro, pixels_off: off.macro, single_macro_crack: single };
});

await step('the force network at the peak drew both kinds of force', async () => {
  await page.waitForSelector('section[aria-labelledby="sec-force-network-at-the-peak"] canvas', { timeout: 20000 });
  await page.waitForTimeout(300);
  const comp = await canvasPixels('section[aria-labelledby="sec-force-network-at-the-peak"] figure:nth-of-type(1) canvas', { line: '#1b2a6b' });
  const tens = await canvasPixels('section[aria-labelledby="sec-force-network-at-the-peak"] figure:nth-of-type(2) canvas', { line: '#d62728' });
  check(comp.line + tens.line > 50, `force lines not drawn: ${JSON.stringify({ comp, tens })}`);
  await shot('job-dry');
  check(!pageErrors.length, `errors in the page: ${pageErrors.join(' | ')}`);
  return { compressive: comp.line, tensile: tens.line };
});

await step('first paint of the finished job page is under a second (cold cache)', async () => {
  check(dryId, 'no job');
  const runs = [];
  for (let i = 0; i < 3; i++) {
    const p = await context.newPage();
    const cdp = await context.newCDPSession(p);
    await cdp.send('Network.setCacheDisabled', { cacheDisabled: true });
    await p.goto(`${base}/#/jobs/${dryId}`);
    await p.waitForFunction(() => {
      const c = document.querySelector('section[aria-labelledby="sec-stress-against-strain"] canvas');
      if (!c) return false;
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0; for (let k = 0; k < d.length; k += 4) if (d[k + 3] > 20 && Math.abs(d[k] - 31) < 28 && Math.abs(d[k + 1] - 78) < 28 && Math.abs(d[k + 2] - 156) < 28) n++;
      if (n > 50 && !window.__curveAt) window.__curveAt = performance.now();
      return n > 50;
    }, null, { polling: 'raf', timeout: 10000 });
    await p.waitForFunction(() => {
      const c = document.querySelector('section[aria-labelledby="sec-crack-viewer"] canvas[data-painted]');
      if (c && !window.__crackAt) window.__crackAt = performance.now();
      return !!c;
    }, null, { polling: 'raf', timeout: 10000 });
    runs.push(await p.evaluate(() => ({
      first_contentful_paint_ms: performance.getEntriesByName('first-contentful-paint')[0]?.startTime,
      summary_and_curve_drawn_ms: window.__curveAt,
      crack_viewer_drawn_ms: window.__crackAt,
      dom_content_loaded_ms: performance.getEntriesByType('navigation')[0]?.domContentLoadedEventEnd,
    })));
    await p.close();
  }
  const med = (k) => runs.map((r) => r[k]).sort((a, b) => a - b)[1];
  const info = { runs, median_fcp_ms: med('first_contentful_paint_ms'), median_curve_ms: med('summary_and_curve_drawn_ms'), median_crack_ms: med('crack_viewer_drawn_ms') };
  results.first_paint = info;
  check(info.median_fcp_ms < 1000, `first contentful paint ${info.median_fcp_ms} ms`);
  check(info.median_curve_ms < 1000, `curve drawn after ${info.median_curve_ms} ms`);
  return info;
});

let fluidMissing = false;
await step('a wet job shows pore pressure, fluid speed and the pore-fluid view', async () => {
  const r = await api('POST', '/api/v1/jobs', { width_mm: 8, height_mm: 8, strain_rate_per_s: 1.0, saturation: 1.0 });
  check(r.status === 201, `POST /api/v1/jobs answered ${r.status}: ${r.text}`);
  const job = await waitJob(r.json.id, 400);
  if (job.status === 'failed' && /not available yet/.test(job.error || '')) {
    fluidMissing = true;
    throw new Skip(`this build has no pore fluid yet (the job says: ${job.error})`);
  }
  check(job.status === 'succeeded', `the wet job ${job.status}: ${job.error}`);
  await page.goto(`${base}/#/jobs/${job.id}`);
  await page.waitForSelector('section[aria-labelledby="sec-mean-pore-pressure-against-strain"] canvas');
  await page.waitForSelector('section[aria-labelledby="sec-pore-fluid"] canvas.specimen-canvas[data-painted]', { timeout: 20000 });
  await page.waitForTimeout(500);
  const pressure = await canvasPixels('section[aria-labelledby="sec-mean-pore-pressure-against-strain"] canvas', { line: '#16a085' });
  const fluid = await canvasPixels('section[aria-labelledby="sec-pore-fluid"] canvas.specimen-canvas');
  check(pressure.line > 30, `Fig. 16 plot drew ${pressure.line} pixels`);
  check(fluid.drawn > 1000, `the fluid view drew ${fluid.drawn} pixels`);
  await shot('job-wet');
  return { job: job.id, pressure_pixels: pressure.line, fluid_pixels: fluid.drawn };
});

await step('a bad sweep value shows its error at the sweep axis', async () => {
  await page.goto(`${base}/#/studies/new`);
  await page.waitForSelector('#sweep-0-values');
  check((await page.inputValue('#sweep-0-field')) === 'saturation', 'the first axis is not saturation');
  await page.fill('#sweep-0-values', '0, 2');
  await page.click('#study-submit');
  await page.waitForFunction(() => document.querySelector('#sweep-0-error')?.textContent.length > 0, null, { timeout: 10000 });
  return { message: await page.textContent('#sweep-0-error') };
});

let studyId = null;
await step('a 3 x 2 study built from a range shows its six jobs and Fig. 10', async () => {
  await page.goto(`${base}/#/studies/new`);
  await page.waitForSelector('#sweep-0-values');
  // Saturation 0 to 1 in steps of 0.5 over two seeds; without the pore fluid (skipped
  // above), three dry strain rates instead, so the table and Fig. 10 are still checked.
  if (fluidMissing) await page.selectOption('#sweep-0-field', 'strain_rate_per_s');
  await page.selectOption('#sweep-0-mode', 'range');
  await page.fill('#sweep-0-from', fluidMissing ? '0.5' : '0');
  await page.fill('#sweep-0-to', '1');
  await page.fill('#sweep-0-step', fluidMissing ? '0.25' : '0.5');
  await page.click('#sweep-add');
  await page.selectOption('#sweep-1-field', 'seed');
  await page.fill('#sweep-1-values', '1, 2');
  await page.fill('#base-width_mm', '8');
  await page.fill('#base-height_mm', '8');
  if (!fluidMissing) await page.fill('#base-strain_rate_per_s', '1.0');
  check(await page.isDisabled('#base-seed'), 'the swept seed is still editable in the base');
  const count = await page.textContent('#study-count');
  check(/create 6 jobs \(3 \S+ × 2 seed\)/.test(count), `the form announces "${count}"`);
  await shot('new-study');
  await page.click('#study-submit');
  await page.waitForURL(/#\/studies\/\d+$/, { timeout: 15000 });
  studyId = Number(/#\/studies\/(\d+)$/.exec(page.url())[1]);
  const sent = (await api('GET', `/api/v1/studies/${studyId}`)).json;
  check(JSON.stringify(sent.sweep[fluidMissing ? 'strain_rate_per_s' : 'saturation']) === (fluidMissing ? '[0.5,0.75,1]' : '[0,0.5,1]'), `the range was sent as ${JSON.stringify(sent.sweep)}`);
  await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#study-status')?.textContent), null, { timeout: 600000, polling: 500 });
  const status = await page.textContent('#study-status');
  check(status === 'succeeded', `the study ${status}`);
  await page.waitForFunction(() => document.querySelectorAll('#study-jobs tbody tr').length === 6, null, { timeout: 15000 });
  await page.waitForSelector('#fig10 canvas', { timeout: 15000 });
  await page.waitForTimeout(500);
  const fig10 = await canvasPixels('#fig10 canvas', { mean: STRESS_BLUE });
  check(fig10.mean > 20, `Fig. 10 drew ${fig10.mean} pixels of its mean line`);
  await page.waitForSelector('#fig9 canvas', { timeout: 20000 });
  const rows = await page.$$eval('#study-jobs tbody tr', (trs) => trs.map((tr) => tr.innerText.replace(/\s+/g, ' ')));
  await shot('study');
  return { study: studyId, count, fig10_pixels: fig10.mean, rows };
});

await step('/api/docs, linked from the header, shows every operationId with its examples, offline', async () => {
  await page.goto(`${base}/#/`);
  const href = await page.getAttribute('#api-docs-link', 'href');
  check(href === '/api/docs', `the header links the reference as ${href}`);
  const before = offsite.length;
  await page.click('#api-docs-link');
  await page.waitForURL(/\/api\/docs$/, { timeout: 10000 });
  const doc = (await api('GET', '/api/v1/openapi.json')).json;
  const ids = Object.values(doc.paths).flatMap((item) => Object.values(item).map((op) => op.operationId));
  await page.waitForSelector('[data-section-id*="operation/"]', { timeout: 30000 });
  const shown = await page.$$eval('[data-section-id*="operation/"]', (els) => els.map((e) => e.dataset.sectionId.split('operation/').pop()));
  const missing = ids.filter((id) => !shown.includes(id));
  check(!missing.length, `operations not shown: ${missing.join(', ')}`);
  // Each operation's examples are tabs beside its request payload; one of them opened.
  const tabs = await page.$$eval('[data-section-id*="operation/"]', (els) => els.map((e) => [...e.querySelectorAll('[role="tab"]')].map((t) => t.textContent.trim())));
  const without = tabs.filter((t) => !(t.includes('curl') && t.includes('Python client'))).length;
  check(!without, `${without} operations without both a curl and a Python example`);
  await page.locator('[data-section-id$="operation/submitJob"] [role="tab"]', { hasText: 'Python client' }).first().click();
  const code = await page.textContent('[data-section-id$="operation/submitJob"]');
  check(/porodem\.Client/.test(code) && /client\.submit\(/.test(code), 'the Python example of submitJob is not shown');
  check(offsite.length === before, `the reference page asked the internet for ${offsite.slice(before).join(', ')}`);
  return { operations: ids.length };
});

await step('a calibration: refusal at its field, convergence per target, a study from the set', async () => {
  // The target: E of this tiny specimen at E_c = 35 GPa; the calibration starts at 27 GPa.
  const ref = await api('POST', '/api/v1/jobs', { width_mm: 8, height_mm: 8, strain_rate_per_s: 1.0, seed: 5, contact_modulus_gpa: 35 });
  check(ref.status === 201, `POST answered ${ref.status}: ${ref.text}`);
  const target = (await waitJob(ref.json.id, 120)).summary.elastic_modulus_gpa;
  await page.goto(`${base}/#/calibrations/new`);
  await page.waitForSelector('#cal-target-elastic_modulus_gpa');
  await page.fill('#cal-target-elastic_modulus_gpa', String(target));
  await page.uncheck('#cal-free-contact_tensile_strength_mpa');
  await page.fill('#calbase-width_mm', '8');
  await page.fill('#calbase-height_mm', '8');
  await page.fill('#calbase-strain_rate_per_s', '1.0');
  await page.fill('#cal-seeds', '5, 5');
  await page.click('#calibration-submit');
  await page.waitForFunction(() => document.querySelector('#cal-seeds-error')?.textContent.length > 0, null, { timeout: 10000 });
  const refusal = await page.textContent('#cal-seeds-error');
  await page.fill('#cal-seeds', '5');
  await page.click('#calibration-submit');
  await page.waitForURL(/#\/calibrations\/\d+$/, { timeout: 15000 });
  await page.waitForFunction(() => ['succeeded', 'failed', 'cancelled'].includes(document.querySelector('#calibration-status')?.textContent), null, { timeout: 300000, polling: 500 });
  const status = await page.textContent('#calibration-status');
  check(status === 'succeeded', `the calibration ${status}: ${await page.textContent('#calibration-reason')}`);
  await page.waitForSelector('#convergence canvas', { timeout: 15000 });
  await page.waitForTimeout(500);
  const plot = await canvasPixels('#convergence canvas', { mean: STRESS_BLUE });
  check(plot.mean > 10, `the convergence plot drew ${plot.mean} pixels of its mean line`);
  const iterations = await page.$$eval('#calibration-iterations tbody tr', (trs) => trs.length);
  await shot('calibration');
  await page.click('#study-from-calibration');
  await page.waitForURL(/#\/studies\/\d+$/, { timeout: 15000 });
  return { target, refusal, iterations, convergence_pixels: plot.mean, study: page.url() };
});

await step('a running job is cancelled from the dashboard', async () => {
  const r = await api('POST', '/api/v1/jobs', { width_mm: 40, height_mm: 40, strain_rate_per_s: 0.01, seed: 7 });
  check(r.status === 201, `POST answered ${r.status}: ${r.text}`);
  const id = r.json.id;
  await page.goto(`${base}/#/`);
  const btn = page.locator(`button[aria-label="Cancel job ${id}"]`);
  await btn.waitFor({ timeout: 15000 });
  // Live progress: the row's strain moves while the job runs (Server-Sent Events).
  const strainCell = `tr[data-job="${id}"] td.strain`;
  await page.waitForFunction((s) => Number(document.querySelector(s)?.textContent) > 0, strainCell, { timeout: 60000 });
  const first = Number(await page.textContent(strainCell));
  await page.waitForFunction(([s, v]) => Number(document.querySelector(s)?.textContent) > v, [strainCell, first], { timeout: 60000 });
  const second = Number(await page.textContent(strainCell));
  await shot('dashboard');
  await btn.click();
  await page.waitForFunction((jid) => document.querySelector(`tr[data-job="${jid}"] .status-cell`)?.textContent === 'cancelled', id, { timeout: 15000 });
  return { job: id, strain_seen_percent: [first, second] };
});

await step('reproductions: a quick one started from the page, its rows, jobs and report', async () => {
  await page.goto(`${base}/#/reproductions`);
  await page.waitForSelector('#new-reproduction-quick');
  check(await page.$('nav a[href="#/reproductions"]'), 'the header has no Reproductions link');
  await page.click('#new-reproduction-quick');
  await page.waitForURL(/#\/reproductions\/\d+$/, { timeout: 15000 });
  const id = Number(page.url().split('/').pop());
  await page.waitForSelector('#reproduction-table tbody tr', { timeout: 15000 });
  // Its five real jobs are not needed here: cancel them (the report builder and a quick run
  // end to end have their own tests).
  const rep = await api('GET', `/api/v1/reproductions/${id}`);
  for (const sid of Object.values(rep.json.studies)) await api('DELETE', `/api/v1/studies/${sid}`);
  const rows = await page.$$eval('#reproduction-table tbody tr', (trs) => trs.length);
  check(rows === rep.json.rows.length, `the page shows ${rows} rows, the service ${rep.json.rows.length}`);
  const jobLink = await page.$eval('#reproduction-table tr[data-row="dry_tensile_strength_dyn"] a[href^="#/jobs/"]', (a) => a.getAttribute('href'));
  check(/^#\/jobs\/\d+$/.test(jobLink), `the f_t row links to ${jobLink}`);
  const href = await page.getAttribute('#reproduction-report', 'href');
  check(href === `/api/v1/reproductions/${id}/report.html`, `the report link is ${href}`);
  const report = await (await fetch(base + href)).text();
  check(!/https?:\/\//.test(report), 'the report refers to http(s)://');
  check((report.match(/<svg/g) || []).length === 5, 'the report does not hold five <svg>');
  await shot('reproduction');
  await page.goto(`${base}/#/reproductions`);
  await page.waitForSelector(`#reproductions-table tr[data-reproduction="${id}"]`, { timeout: 10000 });
  return { reproduction: id, rows, job_link: jobLink };
});

await step('a finished job purged from its page (after a confirmation) shows as purged', async () => {
  check(dryId, 'no job');
  await page.goto(`${base}/#/jobs/${dryId}`);
  await page.waitForSelector('#purge-job:not([hidden])', { timeout: 15000 });
  page.once('dialog', (d) => d.dismiss());
  await page.click('#purge-job');
  check(!(await api('GET', `/api/v1/jobs/${dryId}`)).json.purged, 'dismissing the confirmation purged the job');
  page.once('dialog', (d) => d.accept());
  await page.click('#purge-job');
  await page.waitForFunction(() => /purged/.test(document.querySelector('#job-status')?.textContent), null, { timeout: 10000 });
  check((await api('GET', `/api/v1/jobs/${dryId}`)).json.purged === true, 'the service does not show the job purged');
  check(await page.isHidden('#purge-job'), 'a purged job still offers purge');
  await page.goto(`${base}/#/`);
  await page.waitForFunction((id) => /purged/.test(document.querySelector(`tr[data-job="${id}"] .status-cell`)?.textContent), dryId, { timeout: 10000 });
  check(!offsite.length, `requests left 127.0.0.1: ${offsite.join(', ')}`);
  return { job: dryId };
});

await step('100,000 particles: crack viewer repaint time', async () => {
  const timing = await page.evaluate(() => {
    const n = 100000, side = Math.ceil(Math.sqrt(n)), d = 1.4e-3;
    const x0 = new Float64Array(n), y0 = new Float64Array(n), ux = new Float64Array(n), uy = new Float64Array(n), radius = new Float64Array(n);
    const role = new Uint8Array(n), weak = new Uint8Array(n);
    const a = [], b = [];
    for (let i = 0; i < n; i++) {
      const cx = i % side, cy = Math.floor(i / side);
      x0[i] = cx * d; y0[i] = cy * d; radius[i] = 0.55 * d; uy[i] = 1e-7 * cy;
      role[i] = cy === 0 ? 1 : cy === side - 1 ? 2 : 0; weak[i] = cy === side >> 1 && (cx < 3 || cx > side - 4) ? 1 : 0;
      if (cx + 1 < side && i + 1 < n) { a.push(i); b.push(i + 1); }
      if (i + side < n) { a.push(i); b.push(i + side); }
    }
    const intact = new Uint8Array(a.length).map((_, k) => (Math.abs(y0[a[k]] - y0[b[k]]) > 0 && Math.floor(a[k] / side) === side >> 1 ? 0 : 1));
    const v = new window.PoroDEM.CrackViewer('benchmark');
    v.canvas.style.width = '1000px';
    document.body.append(v.canvas);
    v.setSnapshot({ n, x0, y0, ux, uy, radius, role, weak, bondA: Int32Array.from(a), bondB: Int32Array.from(b), intact });
    v.resize();
    const times = (show) => { Object.assign(v.show, show); const t = []; for (let k = 0; k < 5; k++) { v.setMagnification(100 + k); v.draw(); t.push(v.lastPaintMs); } return t.sort((p, q) => p - q)[2]; };
    const res = { particles: n, bonds: a.length, canvas: `${v.canvas.width}x${v.canvas.height}`,
      particles_ms: times({ particles: true, bonds: false, broken: true }),
      particles_bonds_ms: times({ particles: true, bonds: true, broken: true }) };
    v.zoom = 6;
    res.zoomed_x6_particles_bonds_ms = times({ particles: true, bonds: true, broken: true });
    v.canvas.remove();
    return res;
  });
  results.particles_100k = timing;
  check(timing.particles_ms < 500, `repaint of 100,000 particles took ${timing.particles_ms} ms`);
  return timing;
});

await finish();
