// The one place that knows the JSON shapes of the API. Every response is turned here into
// the plain shapes the pages draw (SI lengths in m, stress in MPa, strain in %), so aligning
// with a changed route means editing this file only. Each function accepts the shapes the
// service may send: arrays of records or columns of arrays, SI or user-unit field names.

const isObj = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

// The first array found at json itself or under one of the keys.
function listOf(json, keys) {
  if (Array.isArray(json)) return json;
  if (!isObj(json)) return [];
  for (const k of keys) if (Array.isArray(json[k])) return json[k];
  return [];
}

// Columns {name: values[]} from: {columns:[names], rows|data:[[...]]}, an array of records,
// or an object of arrays (optionally under one of the keys).
function columnsOf(json, keys = []) {
  if (isObj(json) && Array.isArray(json.columns) && typeof json.columns[0] === 'string' &&
      Array.isArray(json.rows || json.data)) {
    const rows = json.rows || json.data;
    const out = {};
    json.columns.forEach((name, i) => { out[name] = rows.map((r) => r[i]); });
    return out;
  }
  let src = json;
  if (isObj(json)) for (const k of [...keys, 'data']) if (json[k] !== undefined) { src = json[k]; break; }
  if (Array.isArray(src)) {
    const out = {};
    if (src.length && isObj(src[0])) {
      for (const name of Object.keys(src[0])) out[name] = src.map((r) => r[name]);
    }
    return out;
  }
  if (isObj(src)) {
    const out = {};
    for (const [k, v] of Object.entries(src)) if (Array.isArray(v)) out[k] = v;
    return out;
  }
  return {};
}

// One column by its possible names, each [name, factor to the wanted unit].
function col(cols, names) {
  for (const [name, factor] of names) {
    const v = cols[name];
    if (Array.isArray(v)) return factor === 1 ? v.map(Number) : v.map((x) => Number(x) * factor);
  }
  return null;
}

function field(obj, names, fallback) {
  if (!isObj(obj)) return fallback;
  for (const [name, factor] of names) {
    if (obj[name] !== undefined && obj[name] !== null) {
      return typeof obj[name] === 'number' ? obj[name] * factor : obj[name];
    }
  }
  return fallback;
}

const LENGTH = (base) => [[base, 1], [`${base}_m`, 1], [`${base}_mm`, 1e-3]];

export function apiError(json) {
  const e = isObj(json) && isObj(json.error) ? json.error : (isObj(json) ? json : {});
  return { code: e.code || '', message: e.message || (typeof json?.error === 'string' ? json.error : ''),
           field: e.field || '' };
}

// GET /parameters: [{name, unit, default, min, max, choices, description, group, type}],
// or {fields|parameters: [...]}, or the JSON schema {properties: {name: {...}}}.
export function parameterTable(json) {
  let rows = listOf(json, ['fields', 'parameters']);
  if (!rows.length && isObj(json)) {
    const props = json.properties || json.schema?.properties;
    if (isObj(props)) {
      rows = Object.entries(props).map(([name, s]) => ({
        name, unit: s['x-unit'] ?? '', default: s.default, min: s.minimum, max: s.maximum,
        choices: s.enum, description: String(s.description || '').replace(/\s*\[[^\]]*\]$/, ''),
        group: s['x-group'] ?? 'other', type: s.type,
      }));
    }
  }
  return rows.map((r) => {
    const choices = Array.isArray(r.choices) && r.choices.length ? r.choices.map(String) : null;
    const type = choices ? 'string' : (r.type === 'integer' || r.integer === true ? 'integer' : 'number');
    return {
      name: String(r.name), unit: r.unit === '-' ? '' : String(r.unit ?? ''),
      default: r.default, min: r.min ?? r.minimum, max: r.max ?? r.maximum,
      choices, description: String(r.description ?? ''), group: String(r.group ?? 'other'), type,
    };
  });
}

// A job: {id, kind, status, progress, params, summary, error, timestamps, study_id}.
export function job(json) {
  const j = isObj(json) && isObj(json.job) ? json.job : (json || {});
  const p = isObj(j.progress) ? j.progress : {};
  const error = isObj(j.error) ? (j.error.message || JSON.stringify(j.error)) : (j.error || '');
  return {
    id: j.id,
    kind: j.kind || 'tension',
    status: j.status || 'queued',
    // Running, but its progress has not moved for the service's stall time.
    stalled: j.status === 'running' && j.stalled === true,
    error_code: j.error_code ?? null,
    progress: {
      fraction: Number(p.fraction ?? (j.status === 'succeeded' ? 1 : 0)),
      strain_percent: p.strain_percent, stress_mpa: p.stress_mpa, steps: p.steps,
      steps_per_s: p.steps_per_s, eta_s: p.eta_s,
    },
    params: isObj(j.params) ? j.params : (isObj(j.parameters) ? j.parameters : {}),
    summary: isObj(j.summary) ? j.summary : null,
    error,
    created_at: j.created_at ?? j.timestamps?.created ?? j.submitted_at,
    started_at: j.started_at ?? j.timestamps?.started,
    finished_at: j.finished_at ?? j.timestamps?.finished,
    study_id: j.study_id ?? null,
    reused_from: j.reused_from ?? null,
    seed: j.seed ?? j.params?.seed,
  };
}

export function jobList(json) {
  return listOf(json, ['jobs', 'items']).map(job);
}

const COUNT_KEYS = ['queued', 'running', 'succeeded', 'failed', 'cancelled'];

// A study: {id, kind, status, base, sweep, job_count, counts {status: n}, job_ids, created_at}.
export function study(json) {
  const s = isObj(json) && isObj(json.study) ? json.study : (json || {});
  const countsSrc = s.counts || s.status_counts || s.jobs_by_status || {};
  const counts = {};
  for (const k of COUNT_KEYS) counts[k] = Number(countsSrc[k] ?? 0);
  const jobs = Array.isArray(s.jobs) ? s.jobs : [];
  const jobIds = Array.isArray(s.job_ids) ? s.job_ids : jobs.map((x) => (isObj(x) ? x.id : x));
  if (!Object.values(counts).some(Boolean) && jobs.length && isObj(jobs[0])) {
    for (const x of jobs) if (x.status in counts) counts[x.status] += 1;
  }
  const total = Number(s.job_count ?? s.total ?? (jobIds.length || COUNT_KEYS.reduce((a, k) => a + counts[k], 0)));
  const done = counts.succeeded + counts.failed + counts.cancelled;
  let status = s.status;
  if (!status) {
    status = done === total && total > 0
      ? (counts.failed ? 'failed' : (counts.cancelled === total ? 'cancelled' : 'succeeded'))
      : (counts.running || done ? 'running' : 'queued');
  }
  return {
    id: s.id, kind: s.kind || 'tension', status, base: s.base || {}, sweep: s.sweep || {},
    job_count: total, counts, job_ids: jobIds, created_at: s.created_at,
    fraction: Number(s.progress?.fraction ?? s.fraction ?? (total ? done / total : 0)),
    name: s.name || '',
  };
}

export function studyList(json) {
  return listOf(json, ['studies', 'items']).map(study);
}

// One summary row per job, with the swept parameters flattened beside the figures.
export function studySummary(json) {
  const rows = listOf(json, ['jobs', 'rows', 'per_job', 'table']);
  const jobs = rows.map((r) => {
    const params = isObj(r.params) ? r.params : {};
    const summary = isObj(r.summary) ? r.summary : r;
    const pick = (name) => r[name] ?? params[name];
    return {
      job_id: r.job_id ?? r.id,
      status: r.status || (summary.tensile_strength_mpa !== undefined ? 'succeeded' : ''),
      saturation: optNum(pick('saturation')),
      strain_rate_per_s: optNum(pick('strain_rate_per_s')),
      seed: pick('seed') ?? null,
      liquid_viscosity_pa_s: optNum(pick('liquid_viscosity_pa_s')),
      tensile_strength_mpa: num(summary.tensile_strength_mpa),
      strain_at_peak_percent: num(summary.strain_at_peak_percent),
      elastic_modulus_gpa: num(summary.elastic_modulus_gpa),
      broken_fraction_at_peak: num(summary.broken_fraction_at_peak),
      mean_pressure_max_mpa: num(summary.mean_pressure_max_mpa),
    };
  });
  return {
    jobs,
    axes: isObj(json) && Array.isArray(json.axes) ? json.axes.map(String) : [],
    counts: isObj(json) && isObj(json.counts) ? json.counts : null,
    spread: isObj(json) && typeof json.spread === 'string' ? json.spread : '',
  };
}

const num = (v) => (v === undefined || v === null || v === '' ? NaN : Number(v));
const optNum = (v) => (v === undefined || v === null || v === '' ? null : Number(v));

// GET /jobs/{id}/curve: columns in the units the plots use.
export function curve(json) {
  const c = columnsOf(json, ['points', 'curve', 'rows', 'data']);
  const strain = col(c, [['strain_percent', 1], ['strain', 100], ['eps_y', 100]]) || [];
  const n = strain.length;
  const tension = col(c, [['broken_tension', 1]]);
  const shear = col(c, [['broken_shear', 1]]);
  let broken = col(c, [['broken', 1], ['broken_bonds', 1]]);
  if (!broken && (tension || shear)) {
    broken = strain.map((_, i) => (tension ? tension[i] : 0) + (shear ? shear[i] : 0));
  }
  const out = {
    n,
    time_s: col(c, [['time_s', 1], ['time', 1], ['t', 1]]),
    strain_percent: strain,
    stress_mpa: col(c, [['stress_mpa', 1], ['stress', 1e-6], ['sigma_y', 1e-6]]) || new Array(n).fill(NaN),
    broken, broken_tension: tension, broken_shear: shear,
    broken_fraction_percent: col(c, [['broken_fraction_percent', 1], ['broken_percent', 1], ['broken_fraction', 100]]),
    mean_pressure_mpa: col(c, [['mean_pressure_mpa', 1], ['mean_pressure_pa', 1e-6], ['mean_pressure', 1e-6]]),
    mean_fluid_speed_m_s: col(c, [['mean_fluid_speed_m_s', 1], ['mean_fluid_speed', 1]]),
    max_fluid_speed_m_s: col(c, [['max_fluid_speed_m_s', 1], ['max_fluid_speed', 1]]),
    mean_liquid_fraction: col(c, [['mean_liquid_fraction', 1]]),
    vapour_mass_kg: col(c, [['vapour_mass', 1], ['vapour_mass_kg', 1]]),
    vapour_fraction: col(c, [['vapour_fraction', 1]]),
    bonds: isObj(json) ? Number(json.bonds ?? json.bond_count ?? NaN) : NaN,
  };
  return inTimeOrder(out);
}

// Points in time order (a peak point recorded late would otherwise fold the plotted line).
function inTimeOrder(c) {
  const t = c.time_s || c.strain_percent;
  let sorted = true;
  for (let i = 1; i < c.n && sorted; i++) sorted = t[i] >= t[i - 1];
  if (sorted) return c;
  const order = Array.from({ length: c.n }, (_, i) => i).sort((a, b) => t[a] - t[b]);
  for (const [k, v] of Object.entries(c)) if (Array.isArray(v) && v.length === c.n) c[k] = order.map((i) => v[i]);
  return c;
}

// GET /jobs/{id}/snapshots: [{name, strain_percent, stress_mpa, time_s}], sorted by strain.
export function snapshotList(json) {
  const items = listOf(json, ['snapshots', 'items']);
  return items.map((s) => {
    if (typeof s === 'string') return { name: s, strain_percent: strainFromLabel(s), stress_mpa: NaN };
    const name = s.name ?? s.label;
    return {
      name: String(name),
      label: String(s.label ?? name),
      strain_percent: Number(field(s, [['strain_percent', 1], ['strain', 100]], strainFromLabel(String(name)))),
      stress_mpa: Number(field(s, [['stress_mpa', 1], ['stress', 1e-6]], NaN)),
      time_s: Number(field(s, [['time_s', 1], ['time', 1]], NaN)),
      fluid: typeof s.fluid === 'boolean' ? s.fluid : null,
    };
  }).sort((a, b) => (a.strain_percent || 0) - (b.strain_percent || 0));
}

function strainFromLabel(name) {
  const m = /strain_([0-9.eE+-]+)pct/.exec(name);
  return m ? Number(m[1]) : (name === 'initial' ? 0 : NaN);
}

const ROLE_NAMES = { free: 0, bottom: 1, top: 2, fixed: 3, moved: 2, blocked: 1 };

function typed(arr, Type) {
  if (!arr) return null;
  const out = new Type(arr.length);
  for (let i = 0; i < arr.length; i++) out[i] = arr[i];
  return out;
}

// GET /jobs/{id}/snapshots/{name}: particles (current and reference positions, radius,
// role 0 free, 1 bottom, 2 top, 3 fixed; weak), bonds (a, b, intact) and the pore fluid.
export function snapshot(json) {
  const s = isObj(json) && isObj(json.snapshot) ? json.snapshot : (json || {});
  const pc = columnsOf(s, ['particles']);
  const x = col(pc, LENGTH('x')), y = col(pc, LENGTH('y'));
  let ux = col(pc, LENGTH('ux')), uy = col(pc, LENGTH('uy'));
  let x0 = col(pc, [...LENGTH('x0'), ...LENGTH('x_ref')]), y0 = col(pc, [...LENGTH('y0'), ...LENGTH('y_ref')]);
  const n = (x || x0 || []).length;
  if (!x0 && x) x0 = ux ? x.map((v, i) => v - ux[i]) : x;
  if (!y0 && y) y0 = uy ? y.map((v, i) => v - uy[i]) : y;
  if (!ux && x && x0) ux = x.map((v, i) => v - x0[i]);
  if (!uy && y && y0) uy = y.map((v, i) => v - y0[i]);
  let radius = col(pc, [...LENGTH('radius'), ...LENGTH('r')]);
  if (!radius) { const d = col(pc, [...LENGTH('diameter'), ...LENGTH('d')]); radius = d && d.map((v) => v / 2); }
  const roleRaw = pc.role;
  const role = roleRaw ? Uint8Array.from(roleRaw, (r) => (typeof r === 'string' ? ROLE_NAMES[r] ?? 0 : r)) : null;
  const weak = pc.weak ? Uint8Array.from(pc.weak, (w) => (w ? 1 : 0)) : null;

  const bc = columnsOf(s, ['bonds']);
  const bondA = bc.a || bc.particle_a || bc.bond_a || s.bond_a;
  const bondB = bc.b || bc.particle_b || bc.bond_b || s.bond_b;
  let intact = bc.intact || bc.bond_intact || s.bond_intact;
  if (!intact && bc.broken) intact = bc.broken.map((b) => (b ? 0 : 1));

  return {
    name: String(s.name ?? s.label ?? ''),
    strain_percent: Number(field(s, [['strain_percent', 1], ['strain', 100]], NaN)),
    stress_mpa: Number(field(s, [['stress_mpa', 1], ['stress', 1e-6]], NaN)),
    n,
    x0: typed(x0, Float64Array), y0: typed(y0, Float64Array),
    ux: typed(ux, Float64Array), uy: typed(uy, Float64Array),
    radius: typed(radius, Float64Array), role, weak,
    bondA: typed(bondA, Int32Array), bondB: typed(bondB, Int32Array),
    intact: intact ? Uint8Array.from(intact, (v) => (v ? 1 : 0)) : null,
    fluid: fluid(s.fluid ?? s.pores),
  };
}

// Static specimen data (radius, role, weak, reference positions, bond table) that later
// snapshots may leave out: taken from the initial snapshot.
export function mergeSpecimen(snap, base) {
  if (!base) return snap;
  for (const k of ['x0', 'y0', 'radius', 'role', 'weak', 'bondA', 'bondB']) {
    if (!snap[k] && base[k] && base[k].length) snap[k] = base[k];
  }
  if (!snap.n && base.n) snap.n = base.n;
  if (!snap.ux && snap.x0) snap.ux = new Float64Array(snap.n);
  if (!snap.uy && snap.y0) snap.uy = new Float64Array(snap.n);
  return snap;
}

function fluid(json) {
  if (!json) return null;
  const c = columnsOf(json, ['pores']);
  const px = col(c, [...LENGTH('pore_x'), ...LENGTH('x')]);
  const py = col(c, [...LENGTH('pore_y'), ...LENGTH('y')]);
  if (!px || !px.length) return null;
  // Results written before the cavitation model have no vapour_fraction: no pore held vapour.
  const vapour = col(c, [['vapour_fraction', 1]]);
  return {
    n: px.length,
    x: Float64Array.from(px), y: Float64Array.from(py),
    a: typed(c.pore_a || c.a, Int32Array), b: typed(c.pore_b || c.b, Int32Array),
    c: typed(c.pore_c || c.c, Int32Array),
    pressure_mpa: typed(col(c, [['pressure_mpa', 1], ['pressure', 1e-6], ['pressure_pa', 1e-6]]), Float64Array),
    liquid_fraction: typed(col(c, [['liquid_fraction', 1], ['alpha', 1]]), Float64Array),
    vapour_fraction: vapour && vapour.length === px.length ? Float64Array.from(vapour) : new Float64Array(px.length),
    vx: typed(col(c, [['velocity_x', 1], ['vx', 1], ['velocity_x_m_s', 1]]), Float64Array),
    vy: typed(col(c, [['velocity_y', 1], ['vy', 1], ['velocity_y_m_s', 1]]), Float64Array),
  };
}

// GET /jobs/{id}/breaks: [{strain_percent, bond, particle_a, particle_b, x, y [m], mode}].
export function breaks(json) {
  const c = columnsOf(json, ['breaks', 'items']);
  const strain = col(c, [['strain_percent', 1], ['strain', 100]]) || [];
  const mode = c.mode || [];
  return {
    n: strain.length,
    strain_percent: strain,
    bond: col(c, [['bond', 1]]),
    x: col(c, LENGTH('x')), y: col(c, LENGTH('y')),
    shear: mode.map((m) => (m === 2 || m === 'shear' ? 1 : 0)),
  };
}

// GET /jobs/{id}/force_network: interactions at the peak with their normal force [N]
// (compression positive) and, when sent, the end-point positions.
export function forceNetwork(json) {
  const s = isObj(json) && isObj(json.force_network) ? json.force_network : (json || {});
  const c = columnsOf(s, ['interactions', 'contacts', 'forces']);
  return {
    strain_percent: Number(field(s, [['strain_percent', 1], ['strain', 100]], NaN)),
    a: typed(c.particle_a || c.a, Int32Array), b: typed(c.particle_b || c.b, Int32Array),
    normal: typed(col(c, [['normal_force', 1], ['normal_force_n', 1], ['fn', 1]]), Float64Array),
    bonded: c.bonded ? Uint8Array.from(c.bonded, (v) => (v ? 1 : 0)) : null,
    xa: typed(col(c, LENGTH('xa')), Float64Array), ya: typed(col(c, LENGTH('ya')), Float64Array),
    xb: typed(col(c, LENGTH('xb')), Float64Array), yb: typed(col(c, LENGTH('yb')), Float64Array),
  };
}

// What a calibration may vary and aim at (GET /parameters, "calibration"):
// {free: [name], targets: [{name, unit, label, kind}], limits: {...}}.
export function calibrationTable(json) {
  const c = (isObj(json) && isObj(json.calibration)) ? json.calibration : {};
  return {
    free: Array.isArray(c.free) ? c.free.map(String) : [],
    targets: Array.isArray(c.targets) ? c.targets.map((t) => ({ name: t.name, unit: t.unit || '', label: t.label || t.name, kind: t.kind || 'tension' })) : [],
    limits: c.limits || {},
  };
}

// A calibration: {id, status, stop_reason, message, free, targets {name: value}, seeds,
// tolerance, max_iterations, parameters, result_parameters, best_iteration, progress
// {iteration, max_iterations, jobs_done, jobs_total, fraction}, iterations: [{index,
// parameters, studies, status, targets {name: {mean, std, min, max, n, error, values}},
// max_error}], created_at, finished_at}.
export function calibration(json) {
  const c = json || {};
  const p = c.progress || {};
  return {
    id: c.id, status: c.status || 'running', stop_reason: c.stop_reason || '', message: c.message || '',
    base: c.base || {}, free: c.free || [], targets: c.targets || {}, seeds: c.seeds || [],
    tolerance: Number(c.tolerance), max_iterations: Number(c.max_iterations ?? p.max_iterations),
    parameters: c.parameters || {}, result_parameters: c.result_parameters || {},
    best_iteration: c.best_iteration ?? null,
    iterations: (c.iterations || []).map((it) => ({
      index: it.index, parameters: it.parameters || {}, studies: it.studies || {}, status: it.status,
      targets: it.targets || {}, max_error: it.max_error ?? null,
    })),
    progress: { iteration: Number(p.iteration || 0), jobs_done: Number(p.jobs_done || 0), jobs_total: Number(p.jobs_total || 0),
      fraction: Number(p.fraction || 0) },
    created_at: c.created_at, finished_at: c.finished_at,
  };
}

export function calibrationList(json) {
  return listOf(json, ['calibrations', 'items']).map(calibration);
}

// One Server-Sent Event of /events, as {type: 'job'|'study', id, data} or null. Accepts the
// job (or study) JSON itself, or {type, job|study|data}, or a progress record with an id.
export function event(name, text) {
  let d;
  try { d = JSON.parse(text); } catch { return null; }
  if (!isObj(d)) return null;
  if (isObj(d.job)) return { type: 'job', id: d.job.id, data: d.job };
  if (isObj(d.study)) return { type: 'study', id: d.study.id, data: d.study };
  const type = String(d.type || name || '');
  const id = d.id ?? d.job_id ?? d.study_id;
  if (id === undefined) return null;
  if (type.startsWith('study')) return { type: 'study', id: d.study_id ?? d.id, data: isObj(d.data) ? d.data : d };
  return { type: 'job', id: d.job_id ?? d.id, data: isObj(d.data) ? d.data : d };
}
