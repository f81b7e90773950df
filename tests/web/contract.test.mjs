// Contract test: every response the front end reads (web/src/api.js, web/src/live.js) from
// the real `porodem serve` and from tests/web/mock_server.mjs, checked against the schemas
// of the served /api/v1/openapi.json, so neither the front end's idea of the API nor the
// mock can drift from the service. One wet tiny job gives a curve, snapshots with pore
// fluid, a force network and its breaks with the macro-crack flags.
//   PORODEM_BINARY=build/porodem node --test tests/web/contract.test.mjs
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { check, responseSchema } from './openapi_check.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const binary = process.env.PORODEM_BINARY || join(here, '../../build/porodem');
const TINY = { width_mm: 8, height_mm: 8, strain_rate_per_s: 1.0, saturation: 1.0 };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function freePort() {
  return new Promise((res, rej) => {
    const s = createServer();
    s.once('error', rej);
    s.listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => res(p)); });
  });
}

// Starts `argv` (which listens on port) and waits for /healthz. Returns its base URL.
async function serve(argv, port, cleanups) {
  const proc = spawn(argv[0], argv.slice(1), { stdio: ['ignore', 'ignore', 'inherit'] });
  cleanups.push(() => proc.kill('SIGTERM'));
  const base = `http://127.0.0.1:${port}`;
  for (let t0 = Date.now(); Date.now() - t0 < 60000; await sleep(200)) {
    if (proc.exitCode !== null) throw new Error(`${argv.join(' ')} stopped (exit ${proc.exitCode})`);
    try { if ((await fetch(`${base}/healthz`)).ok) return base; } catch { /* not up yet */ }
  }
  throw new Error(`${argv.join(' ')}: no answer on /healthz within 60 s`);
}

// The events of /api/v1/events as [{event, data}], collected until stop().
function followEvents(base) {
  const events = [];
  const ctrl = new AbortController();
  (async () => {
    const res = await fetch(`${base}/api/v1/events`, { signal: ctrl.signal });
    let buf = '';
    for await (const chunk of res.body) {
      buf += Buffer.from(chunk).toString('utf8');
      let i;
      while ((i = buf.indexOf('\n\n')) >= 0) {
        const block = buf.slice(0, i); buf = buf.slice(i + 2);
        const name = /^event: (.*)$/m.exec(block)?.[1], data = /^data: (.*)$/m.exec(block)?.[1];
        if (name && data) events.push({ event: name, data: JSON.parse(data) });
      }
    }
  })().catch(() => { /* aborted */ });
  return { events, stop: () => ctrl.abort() };
}

// Runs the front end's requests against base; returns [{route, status, method, json}],
// route as the document names it.
async function exchanges(base) {
  const seen = [];
  async function call(method, path, route, body) {
    const res = await fetch(base + path, { method, headers: { 'Content-Type': 'application/json' }, body: body && JSON.stringify(body) });
    const json = await res.json();
    assert.ok(res.ok, `${method} ${path} answered ${res.status}: ${JSON.stringify(json)}`);
    seen.push({ method: method.toLowerCase(), route, status: String(res.status), json });
    return json;
  }
  const live = followEvents(base);
  await sleep(300);
  const table = await call('GET', '/api/v1/parameters', '/api/v1/parameters');
  const job = await call('POST', '/api/v1/jobs', '/api/v1/jobs', TINY);
  let j = job;
  for (const t0 = Date.now(); j.status !== 'succeeded'; await sleep(300)) {
    assert.ok(!['failed', 'cancelled'].includes(j.status), `the job ${j.status}: ${j.error}`);
    assert.ok(Date.now() - t0 < 240000, 'the tiny job did not finish within 240 s');
    j = await call('GET', `/api/v1/jobs/${job.id}`, '/api/v1/jobs/{id}');
  }
  await call('GET', '/api/v1/jobs', '/api/v1/jobs');
  await call('GET', `/api/v1/jobs/${job.id}/curve`, '/api/v1/jobs/{id}/curve');
  const list = await call('GET', `/api/v1/jobs/${job.id}/snapshots`, '/api/v1/jobs/{id}/snapshots');
  for (const s of [list.snapshots[0], list.snapshots[list.snapshots.length - 1]]) {
    await call('GET', `/api/v1/jobs/${job.id}/snapshots/${s.name}`, '/api/v1/jobs/{id}/snapshots/{name}');
  }
  await call('GET', `/api/v1/jobs/${job.id}/force_network`, '/api/v1/jobs/{id}/force_network');
  macroCrackFits(await call('GET', `/api/v1/jobs/${job.id}/breaks`, '/api/v1/jobs/{id}/breaks'), j.summary);
  const study = await call('POST', '/api/v1/studies', '/api/v1/studies', { base: TINY, sweep: { seed: [1] } });
  await call('GET', '/api/v1/studies', '/api/v1/studies');
  await call('GET', `/api/v1/studies/${study.id}`, '/api/v1/studies/{id}');
  await call('GET', `/api/v1/studies/${study.id}/summary`, '/api/v1/studies/{id}/summary');
  // A quick reproduction: created, listed and shown, then its studies cancelled (its rows are
  // pending then; the report builder has its own tests).
  const rep = await call('POST', '/api/v1/reproductions', '/api/v1/reproductions', { quick: true });
  await call('GET', '/api/v1/reproductions', '/api/v1/reproductions');
  await call('GET', `/api/v1/reproductions/${rep.id}`, '/api/v1/reproductions/{id}');
  for (const sid of Object.values(rep.studies)) await fetch(`${base}/api/v1/studies/${sid}`, { method: 'DELETE' });
  const cal = await call('POST', '/api/v1/calibrations', '/api/v1/calibrations', {
    base: { width_mm: 8, height_mm: 8, strain_rate_per_s: 1.0 }, free: [table.calibration.free[0]],
    targets: { [table.calibration.targets[0].name]: 1 }, max_iterations: 1,
  });
  await call('GET', '/api/v1/calibrations', '/api/v1/calibrations');
  await call('GET', `/api/v1/calibrations/${cal.id}`, '/api/v1/calibrations/{id}');
  await fetch(`${base}/api/v1/calibrations/${cal.id}`, { method: 'DELETE' });
  await sleep(500);
  live.stop();
  return { seen, events: live.events };
}

// The document gives the breaks no schema of their own: the shape adapt.macroCrackBonds()
// reads is checked here. A new run flags every break (macro_crack, a column with its unit),
// and the flagged bonds are the macro-crack the summary counts.
function macroCrackFits(breaks, summary) {
  const d = breaks.data;
  assert.ok(Array.isArray(d.macro_crack), 'the breaks of a new run carry no data.macro_crack');
  assert.equal(d.macro_crack.length, breaks.count, 'one macro_crack flag per break');
  assert.equal(d.bond.length, breaks.count, 'one bond per break');
  assert.ok(d.macro_crack.every((v) => typeof v === 'boolean'), 'macro_crack flags are booleans');
  const i = breaks.columns.indexOf('macro_crack');
  assert.ok(i >= 0, 'macro_crack is not among the columns');
  assert.equal(breaks.units[i], 'true|false');
  const flagged = new Set(d.bond.filter((_, k) => d.macro_crack[k])).size;
  assert.equal(breaks.macro_crack_bonds, flagged, 'macro_crack_bonds is not the number of flagged bonds');
  assert.equal(summary.macro_crack_bonds, flagged, 'the summary counts another macro-crack');
  assert.equal(typeof summary.single_macro_crack, 'boolean');
}

const cleanups = [];
after(() => { for (const c of cleanups.reverse()) c(); });

const doc = await new Promise((res, rej) => {
  const p = spawn(binary, ['openapi'], { stdio: ['ignore', 'pipe', 'inherit'] });
  let text = '';
  p.stdout.on('data', (d) => { text += d; });
  p.on('error', rej);
  p.on('close', (code) => (code === 0 ? res(JSON.parse(text)) : rej(new Error(`${binary} openapi: exit ${code}`))));
});

function assertFits({ seen, events }) {
  const problems = [];
  for (const x of seen) {
    const schema = responseSchema(doc, x.method, x.route, x.status);
    for (const p of check(doc, schema, x.json)) problems.push(`${x.method.toUpperCase()} ${x.route} ${p}`);
  }
  const eventSchema = { status: 'JobEvent', progress: 'JobEvent', calibration: 'Calibration' };
  assert.ok(events.some((e) => e.event === 'status'), 'no status event seen');
  for (const e of events) {
    const name = eventSchema[e.event];
    if (!name) { problems.push(`event ${e.event}: not in the document`); continue; }
    for (const p of check(doc, { $ref: `#/components/schemas/${name}` }, e.data)) problems.push(`event ${e.event} ${p}`);
  }
  assert.deepEqual(problems, []);
}

test('the real service answers as its OpenAPI document says', { timeout: 300000 }, async () => {
  const port = await freePort();
  const data = mkdtempSync(join(tmpdir(), 'porodem-contract-'));
  cleanups.push(() => rmSync(data, { recursive: true, force: true }));
  const base = await serve([binary, 'serve', '--port', String(port), '--data', data, '--workers', '1'], port, cleanups);
  assertFits(await exchanges(base));
});

test('the mock server answers as the OpenAPI document says', { timeout: 120000 }, async () => {
  const port = await freePort();
  const base = await serve([process.execPath, join(here, 'mock_server.mjs'), String(port)], port, cleanups);
  assertFits(await exchanges(base));
});
