// The figures of a job's summary (`porodem run --json`) as the job page shows them: the
// few a researcher reads as labelled cards, every figure (raw key, label, value) in a
// table. Pure: no DOM, tested by tests/web/unit/summary.test.mjs.
import { num, int, duration, withUnit } from './format.js';

// [key, label, unit, digits, factor]; unit 'text', 'duration', 'count' or 'bool' (yes/no)
// format by kind.
const LABELLED = [
  ['test', 'Test', 'text'],
  ['tensile_strength_mpa', 'Tensile strength fₜ', 'MPa', 4],
  // A compression run (issue 22; docs/MODEL.md 4a): compression positive.
  ['compressive_strength_mpa', 'Compressive strength f_c', 'MPa', 4],
  ['strain_at_peak_percent', 'Strain at peak', '%', 4],
  ['elastic_modulus_gpa', 'Elastic modulus E', 'GPa', 4],
  ['damage_onset_strain_percent', 'Damage onset strain', '%', 4],
  ['broken_fraction_at_peak', 'Broken bonds at peak', '%', 3, 100],
  ['poisson_ratio', "Poisson's ratio (E band)", '', 3],
  ['zero_dilatancy_strain_percent', 'Strain at zero dilatancy', '%', 4],
  ['zero_dilatancy_stress_ratio', 'Stress at zero dilatancy / f_c', '', 3],
  ['barrel_ratio', 'Barrel ratio (1 − end / middle lateral strain)', '', 3],
  ['crack_pattern', 'Crack pattern (measured)', 'text'],
  ['macro_crack_inclination_deg', 'Macro-crack inclination', 'deg', 3],
  ['max_pore_pressure_max_mpa', 'Pore pressure, max', 'MPa', 6],
  ['notch_particles_left', 'Notch particles, left', 'count'],
  ['notch_particles_right', 'Notch particles, right', 'count'],
  // The crack pattern at the end of the run (docs/MODEL.md "Crack pattern"): the paper's
  // outcome is a single macro-crack between the notches; its detail is in the table below.
  ['single_macro_crack', 'Single macro-crack', 'bool'],
  ['macro_crack_mean_height_mm', 'Macro-crack mean height', 'mm', 4],
  ['macro_crack_tortuosity', 'Macro-crack tortuosity', '', 4],
  ['particles', 'Particles', 'count'],
  ['bonds', 'Bonds', 'count'],
  ['stop_reason', 'Stopped by', 'text'],
  ['wall_s', 'Wall time', 'duration'],
  ['mean_pressure_max_mpa', 'Mean pore pressure, max', 'MPa', 6],
  ['mean_fluid_speed_max_m_s', 'Mean fluid speed, max', 'm/s', 3],
  ['max_fluid_speed_at_peak_m_s', 'Max fluid speed at peak', 'm/s', 3],
  ['cavitated_fraction_max', 'Pore volume holding vapour, max', '%', 3, 100],
  // Labelled in the table only: run control and checks, not results.
  ['steps', 'Steps', 'count'],
  ['dt_s', 'DEM time step', 's', 3],
  ['dt_fluid_s', 'Fluid time step', 's', 3],
  ['achieved_porosity', 'Void fraction reached', '', 3],
  ['coordination_number', 'Coordination number', '', 3],
  ['mean_pressure_min_mpa', 'Mean pore pressure, min', 'MPa', 6],
  ['liquid_mass_drift_rel', 'Liquid mass drift (relative)', '', 3],
  ['gas_mass_drift_rel', 'Gas mass drift (relative)', '', 3],
  ['water_mass_drift_rel', 'Water mass drift, liquid + vapour (relative)', '', 3],
  ['vapour_mass_max_rel', 'Vapour mass, max (relative to the water)', '', 3],
  ['remeshes', 'Remeshes', 'count'],
  ['wall_dem_s', 'Wall time, DEM', 'duration'],
  ['wall_fluid_s', 'Wall time, fluid', 'duration'],
  ['wall_remesh_s', 'Wall time, remeshing', 'duration'],
  ['initial_relaxation_steps', 'Initial state: relaxation steps', 'count'],
  ['initial_broken_bonds', 'Initial state: broken bonds', 'count'],
  ['initial_broken_strong_bonds', 'Initial state: broken strong bonds', 'count'],
  // The crack pattern's detail (the cards hold its outcome).
  ['macro_crack_spans_width', 'Macro-crack spans the width', 'bool'],
  ['macro_crack_joins_notches', 'Macro-crack joins the notches', 'bool'],
  ['macro_crack_bonds', 'Macro-crack: broken bonds', 'count'],
  ['macro_crack_share', 'Breaks in the macro-crack', '%', 3, 100],
  ['macro_crack_height_range_mm', 'Macro-crack height range (max − min)', 'mm', 3],
  ['spanning_crack_clusters', 'Crack clusters spanning the width', 'count'],
  ['crack_clusters', 'Crack clusters', 'count'],
];
const BY_KEY = new Map(LABELLED.map((f) => [f[0], f]));
const CARDS = new Set(LABELLED.slice(0, LABELLED.findIndex(([k]) => k === 'steps')).map(([k]) => k));
// Figures of the pore fluid: a dry run reports them as zeros, which say nothing.
const FLUID = new Set(['mean_pressure_max_mpa', 'mean_fluid_speed_max_m_s', 'max_fluid_speed_at_peak_m_s',
  'cavitated_fraction_max', 'max_pore_pressure_max_mpa']);

function text(key, v) {
  const [, , unit, digits, factor] = BY_KEY.get(key) || [];
  if (unit === 'bool' && typeof v === 'boolean') return v ? 'yes' : 'no';
  if (unit === 'text' || typeof v !== 'number') return typeof v === 'string' ? v : JSON.stringify(v);
  if (unit === 'duration') return duration(v);
  if (unit === 'count') return int(v);
  if (unit === undefined) return num(v, 4);
  return withUnit(v * (factor || 1), unit, digits);
}

// Cards: [{key, label, text}] in LABELLED order, those the summary holds (no fluid figures
// for a dry run).
export function summaryCards(summary, wet) {
  return LABELLED.filter(([k]) => CARDS.has(k) && summary[k] !== undefined && summary[k] !== null &&
    (wet || !FLUID.has(k))).map(([k, label]) => ({ key: k, label, text: text(k, summary[k]) }));
}

// Every figure of the summary, in its order: [{key, label ('' when unlabelled), text}].
export function allFigures(summary) {
  return Object.entries(summary).map(([k, v]) => ({ key: k, label: BY_KEY.get(k)?.[1] || '', text: text(k, v) }));
}
