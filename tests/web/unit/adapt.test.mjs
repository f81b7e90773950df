// adapt.js on the shapes the service sends (api/api.cpp, jobs/results/result_file.cpp).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as adapt from '../../../web/src/adapt.js';

test('a curve in SI columns becomes %, MPa and summed breaks, in time order', () => {
  const c = adapt.curve({ columns: [], units: [], count: 3, data: {
    time: [0, 2, 1], strain: [0, 0.0002, 0.0001], stress: [0, 2e6, 1e6], broken_tension: [0, 3, 1], broken_shear: [0, 1, 0],
    mean_pressure: [1e5, 1e5, 1e5], mean_fluid_speed: [0, 0, 0], max_fluid_speed: [0, 0, 0], mean_liquid_fraction: [1, 1, 1],
    vapour_mass: [0, 0, 0], vapour_fraction: [0, 0, 0] } });
  assert.deepEqual(c.strain_percent, [0, 0.01, 0.02]);
  assert.deepEqual(c.stress_mpa, [0, 1, 2]);
  assert.deepEqual(c.broken, [0, 1, 4]);
  assert.ok(c.mean_pressure_mpa.every((p) => Math.abs(p - 0.1) < 1e-12));
});

test('a snapshot gives reference positions from current positions and displacements', () => {
  const s = adapt.snapshot({ name: '002_peak', label: 'peak', time: 1, strain: 0.0002, stress: 2e6,
    particles: { count: 2, x: [1, 2], y: [3, 4], ux: [0.5, 0], uy: [0, 1], radius: [0.1, 0.1], role: [1, 2], weak: [0, 1] },
    bonds: { count: 1, a: [0], b: [1], intact: [0] } });
  assert.deepEqual([...s.x0], [0.5, 2]);
  assert.deepEqual([...s.y0], [3, 3]);
  assert.equal(s.strain_percent, 0.02);
  assert.equal(s.fluid, null);
  assert.deepEqual([...s.intact], [0]);
});

test('the snapshot list is sorted by strain, in %', () => {
  const list = adapt.snapshotList({ job_id: 1, snapshots: [
    { name: '002_peak', label: 'peak', time: 2, strain: 0.0002, stress: 2e6, particles: 2, fluid: true },
    { name: '000_initial', label: 'initial', time: 0, strain: 0, stress: 0, particles: 2, fluid: true }] });
  assert.deepEqual(list.map((s) => s.name), ['000_initial', '002_peak']);
  assert.equal(list[1].stress_mpa, 2);
});

test('events: status and progress are job events, calibration its own; no JSON is null', () => {
  assert.deepEqual(adapt.event('progress', '{"id":3,"status":"running"}'), { type: 'job', id: 3, data: { id: 3, status: 'running' } });
  assert.equal(adapt.event('calibration', '{"id":2}').type, 'calibration');
  assert.equal(adapt.event('status', 'not json'), null);
});

test('an API error keeps code, message and field', () => {
  assert.deepEqual(adapt.apiError({ error: { code: 'out_of_range', message: 'm', field: 'seed' } }), { code: 'out_of_range', message: 'm', field: 'seed' });
  assert.deepEqual(adapt.apiError(null), { code: '', message: '', field: '' });
});

test('a study from the list has no job ids', () => {
  const s = adapt.study({ id: 1, kind: 'tension', status: 'queued', base: {}, sweep: { seed: [1, 2] }, job_count: 2,
    counts: { queued: 2, running: 0, succeeded: 0, failed: 0, cancelled: 0 }, progress: { fraction: 0 }, created_at: 't' });
  assert.deepEqual(s.job_ids, []);
  assert.equal(s.fraction, 0);
});

test('the macro-crack: the flagged bonds of the breaks, ascending, once each', () => {
  const breaks = (bond, flags) => ({ count: bond.length, columns: [], units: [],
    data: { time: bond.map(() => 0), strain: bond.map(() => 0), bond, particle_a: bond, particle_b: bond,
      x: bond.map(() => 0), y: bond.map(() => 0), mode: bond.map(() => 'tension'), ...(flags ? { macro_crack: flags } : {}) } });
  assert.deepEqual([...adapt.macroCrackBonds(breaks([9, 2, 5, 2, 7], [true, true, false, true, true]))], [2, 7, 9]);
  // Only true counts: the service sends booleans, a truthy 1 or "true" is no flag.
  assert.deepEqual([...adapt.macroCrackBonds(breaks([1, 2, 3], [1, 'true', false]))], []);
  // An older result (no macro_crack) and flags that do not line up with the bonds: none.
  assert.equal(adapt.macroCrackBonds(breaks([1, 2], null)), null);
  assert.equal(adapt.macroCrackBonds(breaks([1, 2], [true])), null);
  assert.equal(adapt.macroCrackBonds({ count: 0 }), null);
  assert.equal(adapt.macroCrackBonds(null), null);
});

test('a reproduction keeps its rows, verdicts and links; the list lacks rows', () => {
  const r = adapt.reproduction({ id: 3, quick: true, seeds: [1], status: 'running', created_at: 't',
    studies: { tension: 4 }, progress: { jobs_done: 1, jobs_total: 5, fraction: 0.3 },
    verdicts: { agrees: 1, pending: 2 }, solver: { solver_id: 'abc' }, verdict_rule: 'rule',
    report_url: '/api/v1/reproductions/3/report.html',
    rows: [{ id: 'dry_tensile_strength_dyn', figure: 'Fig. 2', case_text: 'dry, 1 1/s', paper: { text: '2.7 MPa' },
      rule: 'within 10 %', ours: { mean: 2.6, std: 0, n: 1, values: [{ seed: 1, job_id: 9, value: 2.6 }] },
      verdict: 'agrees', difference: -3.7, difference_text: '-3.7 %', job_ids: [9] },
    { id: 'permeability', figure: 'Section 3', paper: {}, ours: null, verdict: 'not_run', difference: null, job_ids: [] }] });
  assert.equal(r.rows.length, 2);
  assert.deepEqual(r.rows[0].job_ids, [9]);
  assert.equal(r.rows[0].difference, -3.7);
  assert.equal(r.rows[1].ours, null);
  assert.equal(r.rows[1].difference, null);
  assert.equal(r.progress.jobs_total, 5);
  assert.equal(r.report_url, '/api/v1/reproductions/3/report.html');
  const list = adapt.reproductionList({ reproductions: [{ id: 1, progress: {}, studies: {} }], total: 1 });
  assert.deepEqual(list[0].rows, []);
  assert.equal(list[0].report_url, '/api/v1/reproductions/1/report.html');
});

test('presets: the paper cases with their fields and sweep (empty sweep: one job)', () => {
  const list = adapt.presetList({ presets: [
    { name: 'dry_quasi_static', label: 'Dry, quasi-static', description: 'd', params: { saturation: 0 }, sweep: {} },
    { name: 'saturation_series', label: 'Saturation series', params: { strain_rate_per_s: 1 }, sweep: { saturation: [0, 1] } }] });
  assert.equal(list.length, 2);
  assert.deepEqual(list[0].sweep, {});
  assert.deepEqual(list[1].sweep.saturation, [0, 1]);
  assert.equal(list[1].description, '');
  assert.deepEqual(adapt.presetList({}), []);
});

test('a job carries purged and purged_at', () => {
  const j = adapt.job({ id: 3, status: 'succeeded', purged: true, purged_at: '2026-01-01T00:00:00Z' });
  assert.equal(j.purged, true);
  assert.equal(j.purged_at, '2026-01-01T00:00:00Z');
  assert.equal(adapt.job({ id: 4, status: 'queued' }).purged, false);
});
