// A stand-in for `porodem serve` while developing the front end: serves web/dist and the
// REST routes with synthetic results in the shapes of api/api.cpp and jobs/results/result_file.hpp
// (SI units, column arrays). Jobs "run" for a few seconds and report progress by SSE.
// A job of seed 0 answers like a result written before the crack pattern was recorded: no
// crack keys in its summary, no macro_crack in its breaks.
//   node tests/web/mock_server.mjs [port] [dist]
import http from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const port = Number(process.argv[2] || 8099);
const dist = resolve(process.argv[3] || join(here, '../../web/dist'));
const fields = JSON.parse(await readFile(join(here, 'fixtures/parameters.json'), 'utf8')).fields;
// The paper's cases as the service offers them (solver/parameters.cpp, parameter_presets).
const PRESETS = [
  { name: 'dry_quasi_static', label: 'Dry, quasi-static', description: 'the dry specimen at 0.01 1/s', params: { saturation: 0, strain_rate_per_s: 0.01 }, sweep: {} },
  { name: 'saturated_dynamic', label: 'Saturated, dynamic', description: 'alpha_q 1, sealed, at 1.0 1/s', params: { saturation: 1, strain_rate_per_s: 1, boundary: 'sealed' }, sweep: {} },
  { name: 'saturation_series', label: 'Saturation series', description: 'alpha_q 0-1 over seeds 1-3', params: { strain_rate_per_s: 1 }, sweep: { saturation: [0, 0.3, 0.5, 0.7, 1], seed: [1, 2, 3] } },
];
const defaults = Object.fromEntries(fields.map((f) => [f.name, f.default]));

const jobs = new Map(); const studies = new Map(); const clients = new Set();
let nextJob = 1, nextStudy = 1, seq = 1;
const now = () => new Date().toISOString();

function rng(seed) { let s = seed >>> 0 || 1; return () => ((s = (s * 1664525 + 1013904223) >>> 0) / 4294967296); }

// A square-packed specimen with jitter, notches at mid-height, bonds between neighbours.
function specimen(p) {
  const r = rng(p.seed), W = p.width_mm * 1e-3, H = p.height_mm * 1e-3, d = 0.5 * (p.d_min_mm + p.d_max_mm) * 1e-3;
  const nx = Math.max(2, Math.round(W / d)), ny = Math.max(2, Math.round(H / d));
  const x = [], y = [], radius = [], role = [], weak = [];
  for (let j = 0; j < ny; j++) for (let i = 0; i < nx; i++) {
    x.push((i + 0.5) * (W / nx) + (r() - 0.5) * d * 0.1); y.push((j + 0.5) * (H / ny) + (r() - 0.5) * d * 0.1);
    radius.push(0.5 * d * (0.9 + 0.2 * r()));
    role.push(j === 0 ? 1 : j === ny - 1 ? 2 : 0);
    const midRow = j === Math.floor(ny / 2), edge = (i + 0.5) * (W / nx) < p.notch_depth_mm * 1e-3 || (nx - i - 0.5) * (W / nx) < p.notch_depth_mm * 1e-3;
    weak.push(midRow && edge ? 1 : 0);
  }
  const a = [], b = [];
  for (let j = 0; j < ny; j++) for (let i = 0; i < nx; i++) {
    const k = j * nx + i;
    if (i + 1 < nx) { a.push(k); b.push(k + 1); }
    if (j + 1 < ny) { a.push(k); b.push(k + nx); }
  }
  return { nx, ny, x, y, radius, role, weak, a, b, W, H };
}

// The broken bonds: those crossing mid-height (the macro-crack, from the peak snapshot on)
// and, after the peak, every fourth horizontal bond of the row at three quarters of the
// height (isolated breaks, each its own cluster, not the macro-crack).
function cracksOf(sp) {
  const mid = sp.H / 2, row = Math.floor((3 * sp.ny) / 4), macro = [], stray = [];
  sp.a.forEach((a, k) => {
    const b = sp.b[k];
    if ((sp.y[a] - mid) * (sp.y[b] - mid) < 0) macro.push(k);
    else if (b === a + 1 && Math.floor(a / sp.nx) === row && (a % sp.nx) % 4 === 1) stray.push(k);
  });
  return { macro, stray };
}

// GET /jobs/{id}/breaks as jobs/results/result_file.cpp answers: the macro-crack's bonds break at the
// peak, the stray ones after it; macro_crack flags each (left out for seed 0, an older result).
function breaksOf(job) {
  const p = job.params, sp = specimen(p), { macro, stray } = cracksOf(sp);
  const rows = [...macro.map((k) => [k, 0.0002, true]), ...stray.map((k) => [k, 0.00023, false])];
  const cols = ['time', 'strain', 'bond', 'particle_a', 'particle_b', 'x', 'y', 'mode'];
  const data = Object.fromEntries(cols.map((c) => [c, []]));
  for (const [k, strain] of rows) {
    const a = sp.a[k], b = sp.b[k];
    data.time.push(strain / p.strain_rate_per_s); data.strain.push(strain); data.bond.push(k);
    data.particle_a.push(a); data.particle_b.push(b);
    data.x.push(0.5 * (sp.x[a] + sp.x[b])); data.y.push(0.5 * (sp.y[a] + sp.y[b])); data.mode.push('tension');
  }
  const out = { count: rows.length, columns: cols, units: ['s', '1', '1', '1', '1', 'm', 'm', 'tension|shear'], min_strain: null, max_strain: null, data };
  if (p.seed !== 0) {
    out.columns = [...cols, 'macro_crack']; out.units = [...out.units, 'true|false'];
    data.macro_crack = rows.map(([, , m]) => m);
    out.macro_crack_bonds = macro.length;
  }
  return out;
}

// The crack-pattern keys of the summary (solver/tension_simulation.cpp), consistent with breaksOf().
function crackSummary(p) {
  if (p.seed === 0) return {};
  const sp = specimen(p), { macro, stray } = cracksOf(sp);
  const ys = macro.map((k) => 0.5 * (sp.y[sp.a[k]] + sp.y[sp.b[k]]));
  return { single_macro_crack: true, macro_crack_spans_width: true, macro_crack_joins_notches: true,
    spanning_crack_clusters: 1, crack_clusters: 1 + stray.length, macro_crack_bonds: macro.length,
    macro_crack_share: macro.length / (macro.length + stray.length),
    macro_crack_mean_height_mm: (ys.reduce((a, v) => a + v, 0) / ys.length) * 1e3,
    macro_crack_height_range_mm: (Math.max(...ys) - Math.min(...ys)) * 1e3, macro_crack_tortuosity: 1.04 };
}

function curveOf(p) {
  const n = 120, peak = 0.0002, ft = 2.7e6 * (1 - 0.05 * p.saturation);
  const cols = { time: [], strain: [], stress: [], broken_tension: [], broken_shear: [], kinetic_energy: [], mean_pressure: [], mean_fluid_speed: [], max_fluid_speed: [], liquid_mass: [], gas_mass: [], mean_liquid_fraction: [], vapour_mass: [], vapour_fraction: [], gauge_strain: [], stress_bottom: [], lateral_strain: [], lateral_strain_ends: [], volumetric_strain: [], max_pressure: [] };
  for (let i = 0; i < n; i++) {
    const e = (i / (n - 1)) * 0.0003;
    const s = e < peak ? ft * (e / peak) : ft * Math.exp(-(e - peak) / 0.00002);
    cols.time.push(e / p.strain_rate_per_s); cols.strain.push(e); cols.stress.push(s);
    cols.broken_tension.push(Math.round(e < peak ? 20 * (e / peak) ** 4 : 20 + 300 * (1 - Math.exp(-(e - peak) / 0.00003))));
    cols.broken_shear.push(0); cols.kinetic_energy.push(1e-9);
    const wet = p.saturation > 0;
    cols.mean_pressure.push(wet ? 1e5 * (1 + 0.04 * Math.sin(e * 2e4)) : 0);
    cols.mean_fluid_speed.push(wet ? 0.0018 * (e / 0.0003) : 0);
    cols.max_fluid_speed.push(wet ? 0.16 * (e / 0.0003) : 0);
    cols.liquid_mass.push(0); cols.gas_mass.push(0); cols.mean_liquid_fraction.push(p.saturation);
    // Cavitation once the crack opens past the peak (wet runs only).
    const cav = wet && e > peak ? 0.002 * (1 - Math.exp(-(e - peak) / 0.00003)) : 0;
    cols.vapour_mass.push(cav * 1e-9); cols.vapour_fraction.push(cav);
    // The extensometer over the notched middle reads a little more strain; the bottom row carries the same stress.
    cols.gauge_strain.push(1.05 * e); cols.stress_bottom.push(s);
    // The lateral gauges (issue 22): contraction in tension, nu = 0.2; the area strain.
    cols.lateral_strain.push(-0.2 * 1.05 * e); cols.lateral_strain_ends.push(-0.2 * 1.05 * e);
    cols.volumetric_strain.push(0.8 * 1.05 * e); cols.max_pressure.push(wet ? 1.1e5 : 0);
  }
  return cols;
}

function snapshotOf(job, index) {
  const p = job.params, sp = specimen(p), strain = [0, 0.00018, 0.0002, 0.00023][index];
  const mid = sp.H / 2, open = index >= 2 ? (strain - 0.00015) * sp.H * 3 : 0;
  const ux = sp.x.map(() => 0), uy = sp.y.map((yy) => strain * yy + (yy > mid ? open : 0));
  const { macro, stray } = cracksOf(sp), intact = sp.a.map(() => 1);
  if (index >= 2) for (const k of macro) intact[k] = 0;
  if (index >= 3) for (const k of stray) intact[k] = 0;
  const names = ['000_initial', '001_strain_0.0180pct', '002_peak', '003_post_peak'];
  const out = {
    name: names[index], label: names[index].slice(4), time: strain / p.strain_rate_per_s, strain, stress: 2.7e6 * (index === 2 ? 1 : strain / 0.0002),
    particles: { count: sp.x.length, x: sp.x.map((v, i) => v + ux[i]), y: sp.y.map((v, i) => v + uy[i]), ux, uy, radius: sp.radius, role: sp.role, weak: sp.weak },
    bonds: { count: sp.a.length, a: sp.a, b: sp.b, intact },
  };
  if (p.saturation > 0) {
    const pa = [], pb = [], pc = [], px = [], py = [], pr = [], lf = [], vf = [], vx = [], vy = [];
    for (let j = 0; j + 1 < sp.ny; j++) for (let i = 0; i + 1 < sp.nx; i++) {
      const k = j * sp.nx + i;
      for (const [q, r2, s2] of [[k, k + 1, k + sp.nx], [k + 1, k + sp.nx + 1, k + sp.nx]]) {
        pa.push(q); pb.push(r2); pc.push(s2);
        const cx = (sp.x[q] + sp.x[r2] + sp.x[s2]) / 3, cy = (sp.y[q] + sp.y[r2] + sp.y[s2]) / 3;
        px.push(cx); py.push(cy); pr.push(1e5 * (1 + 0.05 * Math.cos(cx * 500))); lf.push(p.saturation * (0.8 + 0.2 * Math.sin(cy * 700)));
        // Vapour in the pores along the opening crack (peak and after).
        vf.push(index >= 2 && Math.abs(cy - mid) < sp.H / 20 ? 0.05 * (1 + Math.cos(cx * 900)) : 0);
        vx.push(0.01 * Math.sin(cy * 300)); vy.push(0.01 * (cy - mid) * 100);
      }
    }
    out.fluid = { pores: { count: pa.length, a: pa, b: pb, c: pc, x: px, y: py, pressure: pr, liquid_fraction: lf, vapour_fraction: vf, velocity_x: vx, velocity_y: vy, volume: pa.map(() => 1e-9) },
      channels: { count: 0, pore_a: [], pore_b: [], aperture: [], type: [] } };
  }
  return out;
}

function jobJson(j) { return { ...j, stalled: false }; }
// A job's status event, as jobs/job_service.cpp sends it.
const statusEvent = (j) => ({ id: j.id, study_id: j.study_id, status: j.status, progress: j.progress, error: j.error, stalled: false, summary: j.summary, reused_from: j.reused_from });
// A study; the list leaves out job_ids, as the service does (ids: the study's jobs then).
function studyJson(s, ids = s.job_ids) {
  const list = ids.map((id) => jobs.get(id));
  const counts = { queued: 0, running: 0, succeeded: 0, failed: 0, cancelled: 0 };
  for (const j of list) counts[j.status]++;
  const done = counts.succeeded + counts.failed + counts.cancelled;
  const status = done === list.length ? (counts.succeeded === list.length ? 'succeeded' : 'failed') : (counts.running || done ? 'running' : 'queued');
  return { ...s, status, job_count: list.length, counts, progress: { fraction: done / list.length } };
}

function send(ev, data) {
  const text = `id: ${seq++}\nevent: ${ev}\ndata: ${JSON.stringify(data)}\n\n`;
  for (const c of clients) c.write(text);
}

function refuse(res, status, code, message, field = null) { json(res, status, { error: { code, message, field } }); }
function json(res, status, body) { res.writeHead(status, { 'Content-Type': 'application/json' }); res.end(JSON.stringify(body)); }

function validate(params, prefix = '') {
  for (const [k, v] of Object.entries(params)) {
    const f = fields.find((x) => x.name === k);
    if (!f) return [400, 'unknown_field', `unknown parameter "${k}"`, prefix + k];
    if (f.choices) { if (!f.choices.includes(v)) return [400, 'out_of_range', `${k} must be one of ${f.choices.join(' ')}, got ${JSON.stringify(v)}`, prefix + k]; continue; }
    if (typeof v !== 'number') return [400, 'wrong_type', `${k} must be a number in [${f.min}, ${f.max}]${f.unit && f.unit !== '-' ? ' ' + f.unit : ''}, got ${JSON.stringify(v)}`, prefix + k];
    if (v < f.min || v > f.max) return [400, 'out_of_range', `${k} must be a number in [${f.min}, ${f.max}]${f.unit && f.unit !== '-' ? ' ' + f.unit : ''}, got ${v}`, prefix + k];
  }
  return null;
}

function submit(params, studyId = null) {
  const id = nextJob++;
  const full = { ...defaults, ...params };
  const j = { id, kind: 'tension', status: 'queued', progress: { fraction: 0, strain_percent: 0, stress_mpa: 0, steps: 0, steps_per_s: 0, eta_s: 0 }, params: full, summary: null, error: null, created_at: now(), started_at: null, finished_at: null, study_id: studyId, seed: full.seed, reused_from: null };
  jobs.set(id, j);
  let t = 0;
  const c = curveOf(full);
  const tick = setInterval(() => {
    if (j.status === 'cancelled') { clearInterval(tick); return; }
    t += 0.1;
    if (j.status === 'queued') { j.status = 'running'; j.started_at = now(); send('status', statusEvent(j)); }
    const i = Math.min(c.strain.length - 1, Math.floor(t * c.strain.length));
    j.progress = { fraction: Math.min(1, t), strain_percent: c.strain[i] * 100, stress_mpa: c.stress[i] * 1e-6, steps: Math.round(t * 20000), steps_per_s: 20000, eta_s: Math.max(0, 1 - t) };
    if (t >= 1) {
      clearInterval(tick);
      j.status = 'succeeded'; j.finished_at = now();
      const sp = specimen(full);
      j.summary = { tensile_strength_mpa: 2.7 * (1 - 0.05 * full.saturation) + 0.02 * full.seed, strain_at_peak_percent: 0.02, elastic_modulus_gpa: 16, broken_fraction_at_peak: 0.006, particles: sp.x.length, bonds: sp.a.length, steps: 20000, dt_s: 2e-8, dt_fluid_s: full.saturation > 0 ? 1e-8 : 0, wall_s: 1.0, stop_reason: 'softened', mean_pressure_max_mpa: full.saturation > 0 ? 0.104 : 0,
        liquid_mass_drift_rel: full.saturation > 0 ? 2e-9 : 0, gas_mass_drift_rel: full.saturation > 0 ? -1e-8 : 0,
        water_mass_drift_rel: full.saturation > 0 ? 2e-9 : 0, cavitated_fraction_max: full.saturation > 0 ? 0.002 : 0,
        vapour_mass_max_rel: full.saturation > 0 ? 4e-7 : 0, ...crackSummary(full) };
      send('status', statusEvent(j));
    } else send('progress', { id, study_id: studyId, status: 'running', progress: j.progress });
  }, 300);
  return j;
}

// Calibrations: accepted and listed, never run (the calibration page shows one at its start).
const CALIBRATION = {
  free: ['contact_modulus_gpa', 'cohesion_mpa', 'contact_tensile_strength_mpa'],
  targets: [{ name: 'elastic_modulus_gpa', unit: 'GPa', label: 'Elastic modulus E', kind: 'tension' },
    { name: 'tensile_strength_mpa', unit: 'MPa', label: 'Tensile strength f_t', kind: 'tension' }],
  limits: { max_seeds: 10, max_iterations: 20, default_iterations: 8, min_tolerance: 0.001, max_tolerance: 0.5, max_running: 2 },
};
const calibrations = new Map();
function calibrationRoute(req, res, id, body) {
  if (!id && req.method === 'POST') {
    const b = JSON.parse(body || '{}');
    const c = { id: calibrations.size + 1, status: 'running', stop_reason: null, message: null, base: b.base || {}, free: b.free,
      targets: b.targets, seeds: b.seeds || [1], tolerance: b.tolerance ?? 0.02, max_iterations: b.max_iterations ?? 8,
      parameters: {}, result_parameters: { ...(b.base || {}) }, best_iteration: null, seed_scatter: null, iterations: [],
      progress: { iteration: 0, max_iterations: b.max_iterations ?? 8, jobs_done: 0, jobs_total: 0, fraction: 0 },
      created_at: now(), finished_at: null };
    calibrations.set(c.id, c);
    return json(res, 201, c);
  }
  if (!id) return json(res, 200, { calibrations: [...calibrations.values()].reverse().map(({ iterations, ...c }) => c), total: calibrations.size, limit: 100, offset: 0 });
  const c = calibrations.get(Number(id)); if (!c) return refuse(res, 404, 'calibration_not_found', `no calibration ${id}`);
  if (req.method === 'DELETE') { c.status = 'cancelled'; c.stop_reason = 'cancelled'; c.finished_at = now(); }
  return json(res, 200, c);
}

// Reproductions: the quick plan's tension study (alpha_q 0, 0.5, 1 at 1.0 1/s) run on the
// mock jobs, one row per case from their f_t against 2.70 MPa, and a minimal report.
const reproductions = new Map();
function reproductionJson(r, detail = true) {
  const js = r.job_ids.map((id) => jobs.get(id));
  const counts = { queued: 0, running: 0, succeeded: 0, failed: 0, cancelled: 0 };
  for (const j of js) counts[j.status]++;
  const done = counts.succeeded + counts.failed + counts.cancelled;
  const status = counts.queued + counts.running ? (counts.running || done ? 'running' : 'queued') : counts.failed ? 'failed' : counts.cancelled ? 'cancelled' : 'succeeded';
  const rows = js.map((j) => {
    const ft = j.summary ? j.summary.tensile_strength_mpa : null;
    const diff = ft == null ? null : (ft / 2.7 - 1) * 100;
    return { id: `mock_ft_${j.params.saturation}`, figure: 'Fig. 10: tensile strength f_t', case: { study: 'tension', saturation: j.params.saturation, strain_rate_per_s: 1.0 },
      case_text: `alpha_q ${j.params.saturation}, 1 1/s`, quantity: 'f_t', unit: 'MPa', paper: { value: 2.7, text: '2.7 MPa', source: 'section 4, Fig. 2' },
      rule: "within 10 % of the paper's value", ours: ft == null ? null : { mean: ft, std: 0, min: ft, max: ft, n: 1, values: [{ seed: 1, job_id: j.id, value: ft }] },
      verdict: j.status !== 'succeeded' ? 'pending' : Math.abs(diff) <= 10 ? 'agrees' : 'differs', difference: diff, difference_text: diff == null ? 'jobs still running' : `${diff.toFixed(1)} %`, job_ids: [j.id] };
  });
  rows.push({ id: 'permeability', figure: 'Section 3: permeability', case: { study: 'permeability' }, case_text: 'pure fluid', quantity: 'permeability', unit: 'm2',
    paper: { value: 4e-16, text: '4e-16 m2', source: 'section 3' }, rule: 'within a factor 2', ours: null, verdict: 'not_run', difference: null, difference_text: 'not in this mock', job_ids: [] });
  const verdicts = { agrees: 0, differs: 0, pending: 0, not_run: 0, no_result: 0 };
  for (const row of rows) verdicts[row.verdict]++;
  const out = { id: r.id, quick: r.quick, seeds: [1], recompute: false, created_at: r.created_at, studies: { tension: r.study_id }, status, counts,
    progress: { jobs_done: done, jobs_total: js.length, fraction: js.length ? done / js.length : 1 }, verdicts,
    solver: { code_version: 'mock', solver_id: 'mock', job_solver_ids: ['mock'], job_code_versions: ['mock'] },
    verdict_rule: 'A row agrees when within 10 % (mock).', report_url: `/api/v1/reproductions/${r.id}/report.html` };
  if (detail) { out.rows = rows; out.jobs = js.map((j) => ({ job_id: j.id, study: 'tension', kind: 'tension', status: j.status, seed: 1, saturation: j.params.saturation, strain_rate_per_s: 1.0 })); }
  return out;
}
function reproductionRoute(req, res, id, sub, body) {
  if (!id && req.method === 'POST') {
    const b = JSON.parse(body || '{}');
    for (const k of Object.keys(b)) if (!['quick', 'seeds', 'recompute'].includes(k)) return refuse(res, 400, 'unknown_field', `unknown field "${k}"`, k);
    if ('quick' in b && typeof b.quick !== 'boolean') return refuse(res, 400, 'wrong_type', 'quick must be true or false', 'quick');
    const sid = nextStudy++;
    const base = { width_mm: 25, height_mm: 25, strain_rate_per_s: 1.0 };
    const s = { id: sid, kind: 'tension', base, sweep: { saturation: [0, 0.5, 1] }, created_at: now(), job_ids: [] };
    studies.set(sid, s);
    s.job_ids = [0, 0.5, 1].map((sat) => submit({ ...base, saturation: sat }, sid).id);
    const r = { id: reproductions.size + 1, quick: b.quick !== false, created_at: now(), study_id: sid, job_ids: s.job_ids };
    reproductions.set(r.id, r);
    return json(res, 201, reproductionJson(r));
  }
  if (!id) return json(res, 200, { reproductions: [...reproductions.values()].reverse().map((r) => reproductionJson(r, false)), total: reproductions.size, limit: 100, offset: 0 });
  const r = reproductions.get(Number(id)); if (!r) return refuse(res, 404, 'reproduction_not_found', `no reproduction ${id}`);
  if (sub === 'report.html') { res.writeHead(200, { 'Content-Type': 'text/html; charset=utf-8' }); return res.end(`<!doctype html><title>mock reproduction ${r.id}</title><h1>Reproduction ${r.id}</h1><svg></svg>`); }
  return json(res, 200, reproductionJson(r));
}

const TYPES = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.css': 'text/css', '.map': 'application/json' };

http.createServer(async (req, res) => {
  const url = new URL(req.url, 'http://x');
  const seg = url.pathname.split('/').filter(Boolean);
  let body = '';
  for await (const chunk of req) body += chunk;
  if (url.pathname === '/healthz') return json(res, 200, { status: 'ok' });
  if (seg[0] !== 'api') {
    const file = join(dist, url.pathname === '/' ? 'index.html' : url.pathname);
    if (!file.startsWith(dist)) return refuse(res, 404, 'not_found', 'no file');
    try { const data = await readFile(file); res.writeHead(200, { 'Content-Type': TYPES[extname(file)] || 'application/octet-stream' }); return res.end(data); } catch { return refuse(res, 404, 'not_found', 'no file'); }
  }
  const [, , what, id, sub, name] = seg;
  if (what === 'parameters') return json(res, 200, { fields, presets: PRESETS, calibration: CALIBRATION, limits: { max_particles_per_job: 200000, max_jobs_per_study: 1000, max_queue: 1000, max_body_bytes: 1048576 } });
  if (what === 'calibrations') return calibrationRoute(req, res, id, body);
  if (what === 'reproductions') return reproductionRoute(req, res, id, sub, body);
  if (what === 'events') {
    res.writeHead(200, { 'Content-Type': 'text/event-stream', 'Cache-Control': 'no-cache' });
    res.write('retry: 2000\n\n');
    clients.add(res); req.on('close', () => clients.delete(res));
    return;
  }
  if (what === 'jobs' && !id) {
    if (req.method === 'POST') {
      const p = JSON.parse(body || '{}'); delete p.kind; delete p.recompute;
      const bad = validate(p); if (bad) return refuse(res, ...bad);
      return json(res, 201, jobJson(submit(p)));
    }
    return json(res, 200, { jobs: [...jobs.values()].reverse().map(jobJson), total: jobs.size, limit: 100, offset: 0 });
  }
  if (what === 'jobs') {
    const j = jobs.get(Number(id)); if (!j) return refuse(res, 404, 'job_not_found', `no job ${id}`);
    if (!sub) {
      if (req.method === 'DELETE') { if (j.status === 'succeeded') return refuse(res, 409, 'already_finished', 'done'); j.status = 'cancelled'; j.error = 'cancelled by request'; send('status', statusEvent(j)); }
      return json(res, 200, jobJson(j));
    }
    if (j.status !== 'succeeded') return refuse(res, 409, 'not_ready', `job ${id} is ${j.status}; results are served once it has succeeded`);
    if (sub === 'curve') {
      const c = curveOf(j.params);
      if (url.searchParams.get('format') === 'csv') { res.writeHead(200, { 'Content-Type': 'text/csv' }); return res.end(Object.keys(c).join(',') + '\n'); }
      return json(res, 200, { columns: Object.keys(c), units: [], count: c.strain.length, data: c, job_id: j.id });
    }
    if (sub === 'snapshots' && !name) return json(res, 200, { job_id: j.id, snapshots: [0, 1, 2, 3].map((i) => { const s = snapshotOf(j, i); return { name: s.name, label: s.label, time: s.time, strain: s.strain, stress: s.stress, particles: s.particles.count, fluid: !!s.fluid }; }) });
    if (sub === 'snapshots') { const i = ['000_initial', '001_strain_0.0180pct', '002_peak', '003_post_peak'].indexOf(name); if (i < 0) return refuse(res, 404, 'snapshot_not_found', 'no snapshot'); return json(res, 200, snapshotOf(j, i)); }
    if (sub === 'force_network') {
      const sp = specimen(j.params);
      const fn = sp.a.map((a, k) => { const vert = Math.abs(sp.y[a] - sp.y[sp.b[k]]) > Math.abs(sp.x[a] - sp.x[sp.b[k]]); return vert ? -0.5 * (1 + Math.sin(k)) : 0.3 * Math.cos(k * 0.7); });
      return json(res, 200, { time: 0, strain: 0.0002, count: sp.a.length, particle_a: sp.a, particle_b: sp.b, normal_force: fn, shear_force: fn.map(() => 0), bonded: fn.map(() => 1) });
    }
    if (sub === 'breaks') return json(res, 200, breaksOf(j));
    if (sub === 'result.h5') { res.writeHead(200, { 'Content-Type': 'application/x-hdf5' }); return res.end('HDF'); }
  }
  if (what === 'studies' && !id) {
    if (req.method === 'POST') {
      const b = JSON.parse(body || '{}');
      const bad = validate(b.base || {}, 'base.'); if (bad) return refuse(res, ...bad);
      const axes = Object.entries(b.sweep || {});
      for (const [k, vs] of axes) for (const v of vs) { const e = validate({ [k]: v }, 'sweep.'); if (e) return refuse(res, ...e); }
      let combos = [{}];
      for (const [k, vs] of axes) combos = combos.flatMap((c) => vs.map((v) => ({ ...c, [k]: v })));
      const sid = nextStudy++;
      const s = { id: sid, kind: 'tension', base: b.base || {}, sweep: b.sweep || {}, created_at: now(), job_ids: [] };
      studies.set(sid, s);
      s.job_ids = combos.map((c) => submit({ ...(b.base || {}), ...c }, sid).id);
      return json(res, 201, studyJson(s));
    }
    return json(res, 200, { studies: [...studies.values()].reverse().map(({ job_ids, ...s }) => studyJson(s, job_ids)), total: studies.size, limit: 100, offset: 0 });
  }
  if (what === 'studies') {
    const s = studies.get(Number(id)); if (!s) return refuse(res, 404, 'study_not_found', `no study ${id}`);
    if (!sub) return json(res, 200, studyJson(s));
    const axes = Object.keys(s.sweep);
    const { counts } = studyJson(s);
    return json(res, 200, { study_id: s.id, axes, counts, jobs: s.job_ids.map((jid) => { const j = jobs.get(jid); const row = { job_id: jid, status: j.status }; for (const a of axes) row[a] = j.params[a]; for (const f of ['tensile_strength_mpa', 'strain_at_peak_percent', 'elastic_modulus_gpa']) row[f] = j.summary ? j.summary[f] : null; return row; }), groups: [], series: [], spread: 'sample standard deviation over the seeds (n - 1); 0 for one job' });
  }
  refuse(res, 404, 'not_found', `no route ${url.pathname}`);
}).listen(port, '127.0.0.1', () => console.log(`mock PoroDEM on http://127.0.0.1:${port}`));
