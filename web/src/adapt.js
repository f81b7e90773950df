// The one place that knows the JSON shapes of the API (api/*_routes.cpp, jobs/results/result_file.cpp;
// schemas in /api/v1/openapi.json, checked by tests/web/contract.test.mjs). Every response
// is turned here into the plain shapes the pages draw: lengths in m, stress in MPa, strain
// in %. Only the shapes the service sends are read; a changed route is a change here.

const isObj = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);
const num = (v) => (v === undefined || v === null || v === '' ? NaN : Number(v));
const optNum = (v) => (v === undefined || v === null || v === '' ? null : Number(v));
const scaled = (arr, factor) => (Array.isArray(arr) ? arr.map((v) => Number(v) * factor) : null);
const typed = (arr, Type) => (Array.isArray(arr) ? Type.from(arr) : null);

// {"error": {code, message, field}}
export function apiError(json) {
  const e = isObj(json) && isObj(json.error) ? json.error : {};
  return { code: e.code || '', message: e.message || '', field: e.field || '' };
}

// GET /parameters: {fields: [{name, unit, description, group, default, type, min, max,
// choices, nullable, unset, keyword, primary, paper}], presets, calibration, limits}.
// keyword: a word the field takes in place of a number (density_scaling: "auto");
// primary: its place among the leading fields (1 first, 0 none); paper: the paper's value.
export function parameterTable(json) {
  return (json?.fields || []).map((r) => ({
    name: r.name, unit: r.unit === '-' ? '' : r.unit, default: r.default, min: r.min, max: r.max,
    choices: r.choices || null, description: r.description, group: r.group, type: r.type,
    unset: r.unset || '', keyword: r.keyword || '', primary: r.primary || 0, paper: r.paper || '',
  }));
}

// GET /parameters, "presets": the paper's cases [{name, label, description, params, sweep}].
export function presetList(json) {
  return (json?.presets || []).map((p) => ({
    name: p.name, label: p.label, description: p.description || '', params: p.params || {}, sweep: p.sweep || {},
  }));
}

// GET /parameters, "calibration": {free: [name], targets: [{name, unit, label, kind}], limits}.
export function calibrationTable(json) {
  const c = json?.calibration || {};
  return { free: c.free || [], targets: c.targets || [], limits: c.limits || {} };
}

// A job (GET /jobs/{id}, the items of GET /jobs, the data of a status or progress event,
// merged onto the job the page holds).
export function job(j) {
  const p = j.progress || {};
  return {
    id: j.id,
    kind: j.kind,
    status: j.status,
    // Running, but its progress has not moved for the service's stall time.
    stalled: j.status === 'running' && j.stalled === true,
    progress: {
      fraction: Number(p.fraction ?? 0),
      strain_percent: p.strain_percent, stress_mpa: p.stress_mpa, steps: p.steps,
      steps_per_s: p.steps_per_s, eta_s: p.eta_s,
    },
    params: j.params || {},
    summary: isObj(j.summary) ? j.summary : null,
    error: j.error || '',
    created_at: j.created_at, started_at: j.started_at, finished_at: j.finished_at,
    study_id: j.study_id ?? null,
    reused_from: j.reused_from ?? null,
    seed: j.seed,
    // Checkpoints: the step its latest run resumed from (null: never), how many runs did,
    // and the finished job this one continues.
    resumed_from_step: j.resumed_from_step ?? null,
    resumes: Number(j.resumes ?? 0),
    continues_job: j.continues_job ?? null,
    // Its result files were deleted (purge or retention); the record and summary stay.
    purged: j.purged === true,
    purged_at: j.purged_at ?? null,
  };
}

export const jobList = (json) => json.jobs.map(job);

// A study: {id, kind, status, base, sweep, job_count, counts {status: n}, progress
// {fraction}, created_at} and, for one study (not in the list), job_ids.
export function study(s) {
  return {
    id: s.id, kind: s.kind, status: s.status, base: s.base || {}, sweep: s.sweep || {},
    job_count: s.job_count, counts: s.counts, job_ids: s.job_ids || [], created_at: s.created_at,
    fraction: Number(s.progress?.fraction ?? 0),
  };
}

export const studyList = (json) => json.studies.map(study);

// GET /studies/{id}/summary: one row per job, the swept parameters beside the figures
// (null while a job has none). The page computes its own group statistics from the rows.
export function studySummary(json) {
  const jobs = json.jobs.map((r) => ({
    job_id: r.job_id,
    status: r.status,
    saturation: optNum(r.saturation),
    strain_rate_per_s: optNum(r.strain_rate_per_s),
    seed: r.seed ?? null,
    liquid_viscosity_pa_s: optNum(r.liquid_viscosity_pa_s),
    tensile_strength_mpa: num(r.tensile_strength_mpa),
    strain_at_peak_percent: num(r.strain_at_peak_percent),
    elastic_modulus_gpa: num(r.elastic_modulus_gpa),
  }));
  return { jobs, axes: json.axes, counts: json.counts, spread: json.spread || '' };
}

// GET /jobs/{id}/curve: {columns, units, count, data: {column: values}} in SI (strain as a
// fraction, Pa); out in %, MPa, m/s, kg, in time order.
export function curve(json) {
  const d = json.data;
  const tension = d.broken_tension, shear = d.broken_shear;
  return inTimeOrder({
    n: d.strain.length,
    time_s: d.time,
    strain_percent: scaled(d.strain, 100),
    stress_mpa: scaled(d.stress, 1e-6),
    broken: tension.map((t, i) => t + shear[i]), broken_tension: tension, broken_shear: shear,
    mean_pressure_mpa: scaled(d.mean_pressure, 1e-6),
    mean_fluid_speed_m_s: d.mean_fluid_speed,
    max_fluid_speed_m_s: d.max_fluid_speed,
    mean_liquid_fraction: d.mean_liquid_fraction,
    vapour_mass_kg: d.vapour_mass,
    vapour_fraction: d.vapour_fraction,
  });
}

// Points in time order (a peak point recorded late would otherwise fold the plotted line).
function inTimeOrder(c) {
  const t = c.time_s;
  let sorted = true;
  for (let i = 1; i < c.n && sorted; i++) sorted = t[i] >= t[i - 1];
  if (sorted) return c;
  const order = Array.from({ length: c.n }, (_, i) => i).sort((a, b) => t[a] - t[b]);
  for (const [k, v] of Object.entries(c)) if (Array.isArray(v) && v.length === c.n) c[k] = order.map((i) => v[i]);
  return c;
}

// GET /jobs/{id}/snapshots: {job_id, snapshots: [{name, label, time, strain, stress,
// particles, fluid}]}, sorted by strain.
export function snapshotList(json) {
  return json.snapshots.map((s) => ({
    name: s.name, label: s.label || s.name,
    strain_percent: s.strain * 100, stress_mpa: s.stress * 1e-6, time_s: s.time, fluid: s.fluid,
  })).sort((a, b) => a.strain_percent - b.strain_percent);
}

// GET /jobs/{id}/snapshots/{name}: particles {x, y (current), ux, uy, radius, role (0 free,
// 1 bottom, 2 top, 3 fixed), weak}, bonds {a, b, intact} and, in wet runs, fluid.pores.
// Out: reference positions x0, y0 and displacements, so the viewer can magnify them.
export function snapshot(s) {
  const p = s.particles;
  return {
    name: s.name,
    strain_percent: s.strain * 100,
    stress_mpa: s.stress * 1e-6,
    n: p.x.length,
    x0: Float64Array.from(p.x, (v, i) => v - p.ux[i]), y0: Float64Array.from(p.y, (v, i) => v - p.uy[i]),
    ux: Float64Array.from(p.ux), uy: Float64Array.from(p.uy),
    radius: Float64Array.from(p.radius), role: Uint8Array.from(p.role), weak: Uint8Array.from(p.weak),
    bondA: Int32Array.from(s.bonds.a), bondB: Int32Array.from(s.bonds.b), intact: Uint8Array.from(s.bonds.intact),
    fluid: s.fluid ? pores(s.fluid.pores) : null,
  };
}

// fluid.pores: {a, b, c (particles), x, y [m], pressure [Pa], liquid_fraction,
// vapour_fraction, velocity_x, velocity_y [m/s]}.
function pores(c) {
  return {
    n: c.x.length,
    x: Float64Array.from(c.x), y: Float64Array.from(c.y),
    a: Int32Array.from(c.a), b: Int32Array.from(c.b), c: Int32Array.from(c.c),
    pressure_mpa: Float64Array.from(c.pressure, (v) => v * 1e-6),
    liquid_fraction: Float64Array.from(c.liquid_fraction),
    vapour_fraction: Float64Array.from(c.vapour_fraction),
    vx: Float64Array.from(c.velocity_x), vy: Float64Array.from(c.velocity_y),
  };
}

// GET /jobs/{id}/force_network: the interactions at the peak, normal force [N] with
// compression positive.
export function forceNetwork(s) {
  return {
    strain_percent: s.strain * 100,
    a: typed(s.particle_a, Int32Array), b: typed(s.particle_b, Int32Array),
    normal: typed(s.normal_force, Float64Array),
  };
}

// GET /jobs/{id}/breaks: {count, columns, units, data: {time, strain, bond, particle_a,
// particle_b, x, y, mode, macro_crack}, macro_crack_bonds}, one row per broken bond. Out:
// the bonds of the macro-crack (data.macro_crack true; indices into the specimen's bonds,
// as a snapshot's bondA/bondB), ascending, or null where the result records none (older
// results have no macro_crack) or its column does not line up with the bonds.
export function macroCrackBonds(json) {
  const d = isObj(json) ? json.data : null;
  if (!isObj(d) || !Array.isArray(d.macro_crack) || !Array.isArray(d.bond) || d.macro_crack.length !== d.bond.length) return null;
  const set = new Set();
  for (let i = 0; i < d.bond.length; i++) {
    const k = d.bond[i];
    if (d.macro_crack[i] === true && Number.isInteger(k) && k >= 0) set.add(k);
  }
  return Int32Array.from(set).sort();
}

// A calibration: {id, status, stop_reason, message, base, free, targets {name: value},
// seeds, tolerance, max_iterations, parameters, result_parameters, best_iteration,
// progress {iteration, max_iterations, jobs_done, jobs_total, fraction}, iterations (not
// in the list): [{index, parameters, studies, status, targets {name: {mean, std, min,
// max, n, error, values}}, max_error}], created_at, finished_at}.
export function calibration(c) {
  const p = c.progress;
  return {
    id: c.id, status: c.status, stop_reason: c.stop_reason || '', message: c.message || '',
    base: c.base, free: c.free, targets: c.targets, seeds: c.seeds,
    tolerance: c.tolerance, max_iterations: c.max_iterations,
    parameters: c.parameters || {}, result_parameters: c.result_parameters || {},
    best_iteration: c.best_iteration ?? null,
    iterations: (c.iterations || []).map((it) => ({
      index: it.index, parameters: it.parameters, studies: it.studies, status: it.status,
      targets: it.targets || {}, max_error: it.max_error ?? null,
    })),
    progress: { iteration: p.iteration, jobs_done: p.jobs_done, jobs_total: p.jobs_total, fraction: p.fraction },
    created_at: c.created_at, finished_at: c.finished_at,
  };
}

export const calibrationList = (json) => json.calibrations.map(calibration);

// A reproduction (GET /reproductions/{id}; the list's items lack rows and jobs): {id, quick,
// seeds, status, created_at, studies {name: id}, counts, progress {jobs_done, jobs_total,
// fraction}, verdicts {agrees, differs, pending, not_run, no_result}, solver {code_version,
// solver_id, job_solver_ids, job_code_versions}, verdict_rule, report_url, rows: [{id,
// figure, case_text, quantity, unit, paper {value | min, max, text, source}, rule, ours
// {mean, std, min, max, n, values [{seed, job_id, value}]} | null, verdict, difference,
// difference_text, job_ids}], jobs: [{job_id, study, status, seed, saturation, ...}]}.
export function reproduction(r) {
  const p = r.progress || {};
  return {
    id: r.id, quick: r.quick === true, seeds: r.seeds || [], status: r.status,
    created_at: r.created_at, studies: isObj(r.studies) ? r.studies : {},
    progress: { jobs_done: p.jobs_done ?? 0, jobs_total: p.jobs_total ?? 0, fraction: Number(p.fraction ?? 0) },
    verdicts: isObj(r.verdicts) ? r.verdicts : {},
    solver: isObj(r.solver) ? r.solver : {},
    verdict_rule: r.verdict_rule || '',
    report_url: r.report_url || `/api/v1/reproductions/${r.id}/report.html`,
    rows: (r.rows || []).map((row) => ({
      id: row.id, figure: row.figure, case_text: row.case_text || '', quantity: row.quantity || '',
      unit: row.unit || '', paper: isObj(row.paper) ? row.paper : {}, rule: row.rule || '',
      ours: isObj(row.ours) ? row.ours : null, verdict: row.verdict,
      difference: optNum(row.difference), difference_text: row.difference_text || '',
      job_ids: row.job_ids || [],
    })),
    jobs: r.jobs || [],
  };
}

export const reproductionList = (json) => json.reproductions.map(reproduction);

// One Server-Sent Event of /events as {type: 'job'|'calibration', id, data}, or null for
// text that is no JSON object. Events "status" and "progress" carry a job's {id,
// study_id, status, progress, ...}; "calibration" carries the calibration.
export const EVENT_NAMES = ['status', 'progress', 'calibration'];
export function event(name, text) {
  let d;
  try { d = JSON.parse(text); } catch { return null; }
  if (!isObj(d)) return null;
  return { type: name === 'calibration' ? 'calibration' : 'job', id: d.id, data: d };
}
