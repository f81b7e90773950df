// The screenshots of docs/screens/ (linked from the README): the new-job form, the study
// form (a saturation range over three seeds) and the API reference (/api/docs), at
// 1280 x 900 in Debian's headless Chromium (playwright-core from web/node_modules), against
// a fresh `porodem serve`. Requests that leave 127.0.0.1 are refused and fail the script.
//   node tests/web/screenshots.mjs build/porodem docs/screens
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const [binary = join(here, '../../build/porodem'), outArg = join(here, '../../docs/screens')] = process.argv.slice(2);
const out = resolve(outArg);
mkdirSync(out, { recursive: true });
const { chromium } = await import(pathToFileURL(join(here, '../../web/node_modules/playwright-core/index.mjs')).href);

const port = await new Promise((res, rej) => {
  const s = createServer();
  s.once('error', rej);
  s.listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => res(p)); });
});
const base = `http://127.0.0.1:${port}`;
const data = mkdtempSync(join(tmpdir(), 'porodem-screens-'));
const server = spawn(binary, ['serve', '--port', String(port), '--data', data, '--workers', '1'], { stdio: 'ignore' });
const offsite = [];
let context = null, code = 0;
try {
  for (let t0 = Date.now(); ;) {
    try { if ((await fetch(`${base}/healthz`)).ok) break; } catch { /* not up yet */ }
    if (Date.now() - t0 > 30000) throw new Error('porodem serve did not answer /healthz within 30 s');
    await new Promise((r) => setTimeout(r, 200));
  }
  const profile = mkdtempSync(join(tmpdir(), 'porodem-screens-chromium-'));
  context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.PORODEM_CHROMIUM || '/usr/bin/chromium', headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking'],
    viewport: { width: 1280, height: 900 },
  });
  await context.route('**/*', (route) => {
    const url = new URL(route.request().url());
    if (url.hostname === '127.0.0.1') return route.continue();
    offsite.push(url.href);
    return route.abort();
  });
  const page = context.pages()[0] || await context.newPage();
  const shot = async (name) => { await page.screenshot({ path: join(out, name) }); console.log(`screens: ${join(out, name)}`); };

  await page.goto(`${base}/#/jobs/new`);
  await page.waitForSelector('fieldset.lead-fields');
  await shot('new-job.png');

  await page.goto(`${base}/#/studies/new`);
  await page.waitForSelector('#sweep-0-values');
  await page.click('button[data-preset="saturation_series"]');
  await page.selectOption('#sweep-0-mode', 'range');
  await page.fill('#sweep-0-from', '0');
  await page.fill('#sweep-0-to', '1');
  await page.fill('#sweep-0-step', '0.25');
  await shot('new-study.png');

  await page.goto(`${base}/api/docs`);
  await page.waitForSelector('[data-section-id$="operation/submitJob"]', { timeout: 30000 });
  await page.$eval('[data-section-id$="operation/submitJob"]', (e) => e.scrollIntoView());
  // Its Python example rather than the payload (Redoc's tabs, in the right-hand panel).
  await page.locator('[data-section-id$="operation/submitJob"] [role="tab"]', { hasText: 'Python client' }).first().click();
  await page.waitForTimeout(300);
  await shot('api-docs.png');
  if (offsite.length) throw new Error(`requests left 127.0.0.1: ${offsite.join(', ')}`);
} catch (e) {
  console.error(`screens: ${e.message}`);
  code = 1;
} finally {
  if (context) await context.close();
  server.kill('SIGTERM');
  await new Promise((r) => { server.once('exit', r); setTimeout(r, 5000); });
  rmSync(data, { recursive: true, force: true });
}
process.exit(code);
