import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { parameterTable } from '../../../web/src/adapt.js';
import { fieldGroups, rangeText, defaultText, primaryFields, differsFromDefault } from '../../../web/src/params.js';

const table = parameterTable(JSON.parse(readFileSync(new URL('../fixtures/parameters.json', import.meta.url))));

test('each group once, in the order of the field table; threads joins loading', () => {
  const groups = fieldGroups(table);
  const names = groups.map(([g]) => g);
  assert.deepEqual(names, [...new Set(table.map((f) => f.group))]);
  const loading = groups.find(([g]) => g === 'loading')[1].map((f) => f.name);
  assert.ok(loading.includes('threads'));
});

test('excluded fields are left out', () => {
  assert.ok(!fieldGroups(table, ['seed']).flatMap(([, fs]) => fs).some((f) => f.name === 'seed'));
});

test('range and default texts', () => {
  assert.equal(rangeText({ choices: ['a', 'b'] }), 'one of a, b');
  assert.equal(rangeText({ min: 0, max: 1, unit: 'MPa' }), '0 – 1 MPa');
  assert.equal(defaultText({ default: null, unset: 'the whole run' }, ''), 'unset (the whole run)');
  assert.equal(defaultText({ default: 2 }, 'mm'), '2 mm');
});

test('the leading fields come from the table (primary), in its order', () => {
  const lead = primaryFields(table).map((f) => f.name);
  assert.deepEqual(lead.slice(0, 3), ['saturation', 'liquid_viscosity_pa_s', 'strain_rate_per_s']);
  for (const f of ['boundary', 'seed', 'width_mm', 'height_mm']) assert.ok(lead.includes(f), f);
  assert.ok(!lead.includes('remesh_distance_mm'));
  assert.ok(primaryFields(table).every((f) => f.paper), 'a leading field without the paper\'s value');
  assert.ok(!primaryFields(table, ['seed']).some((f) => f.name === 'seed'));
});

test('a field differs from its default as values() would send it', () => {
  const width = table.find((f) => f.name === 'width_mm');
  assert.equal(differsFromDefault(width, '50'), false);
  assert.equal(differsFromDefault(width, ' 50.0 '), false);
  assert.equal(differsFromDefault(width, ''), false);
  assert.equal(differsFromDefault(width, '8'), true);
  assert.equal(differsFromDefault(width, 'abc'), true);
  const boundary = table.find((f) => f.name === 'boundary');
  assert.equal(differsFromDefault(boundary, 'sealed'), false);
  assert.equal(differsFromDefault(boundary, 'drained'), true);
});
