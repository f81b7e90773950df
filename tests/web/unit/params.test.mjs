import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { parameterTable } from '../../../web/src/adapt.js';
import { fieldGroups, rangeText, defaultText } from '../../../web/src/params.js';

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
