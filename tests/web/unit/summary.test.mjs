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
