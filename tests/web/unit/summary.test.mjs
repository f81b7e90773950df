import { test } from 'node:test';
import assert from 'node:assert/strict';
import { summaryCards, allFigures } from '../../../web/src/summary.js';

const s = { tensile_strength_mpa: 2.7, damage_onset_strain_percent: 0.012, notch_particles_left: 4, notch_particles_right: 5,
  breaks_shear: 3, contact_list_builds: 120, fluid_advance_every_dem_steps: 1, mean_pressure_max_mpa: 0, stop_reason: 'softened' };

test('cards: labelled figures only, no fluid figures for a dry run', () => {
  const keys = summaryCards(s, false).map((c) => c.key);
  assert.deepEqual(keys, ['tensile_strength_mpa', 'damage_onset_strain_percent', 'notch_particles_left', 'notch_particles_right', 'stop_reason']);
  assert.ok(summaryCards(s, true).some((c) => c.key === 'mean_pressure_max_mpa'));
  assert.equal(summaryCards(s, false)[1].text, '0.012 %');
});

test('all figures: every key, raw, with a label where there is one', () => {
  const all = allFigures(s);
  assert.equal(all.length, Object.keys(s).length);
  assert.deepEqual(all.find((f) => f.key === 'contact_list_builds'), { key: 'contact_list_builds', label: '', text: '120' });
});

test('crack pattern: the outcome as cards (yes/no, mm), the detail in the table only', () => {
  const c = { single_macro_crack: false, macro_crack_spans_width: true, macro_crack_joins_notches: false,
    spanning_crack_clusters: 2, crack_clusters: 14, macro_crack_bonds: 61, macro_crack_share: 0.625,
    macro_crack_mean_height_mm: 25.1234, macro_crack_height_range_mm: 3.21, macro_crack_tortuosity: 1.0731 };
  const cards = summaryCards(c, false);
  assert.deepEqual(cards.map((x) => x.key), ['single_macro_crack', 'macro_crack_mean_height_mm', 'macro_crack_tortuosity']);
  assert.deepEqual(cards.map((x) => x.text), ['no', '25.12 mm', '1.073']);
  const all = Object.fromEntries(allFigures(c).map((f) => [f.key, f]));
  assert.equal(all.macro_crack_spans_width.text, 'yes');
  assert.equal(all.macro_crack_joins_notches.text, 'no');
  assert.equal(all.macro_crack_share.text, '62.5 %');
  assert.equal(all.macro_crack_height_range_mm.text, '3.21 mm');
  assert.equal(all.crack_clusters.text, '14');
  assert.ok(Object.values(all).every((f) => f.label), 'a crack key without a label');
  // An unlabelled boolean keeps its raw text.
  assert.equal(allFigures({ some_flag: true })[0].text, 'true');
});

test('compression: f_c and the compression figures as cards, the pore pressure only wet (issue 22)', () => {
  const c = { test: 'compression', compressive_strength_mpa: 25.1, poisson_ratio: 0.2528, barrel_ratio: 0.01,
    crack_pattern: 'inclined_band', max_pore_pressure_max_mpa: 3.2, zero_dilatancy_stress_ratio: 0.66 };
  const dry = summaryCards(c, false);
  assert.deepEqual(dry.map((x) => x.key), ['test', 'compressive_strength_mpa', 'poisson_ratio', 'zero_dilatancy_stress_ratio',
    'barrel_ratio', 'crack_pattern']);
  assert.equal(dry[0].text, 'compression');
  assert.equal(dry[1].text, '25.1 MPa');
  assert.ok(summaryCards(c, true).some((x) => x.key === 'max_pore_pressure_max_mpa'));
});
