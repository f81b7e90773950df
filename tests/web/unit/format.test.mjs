import { test } from 'node:test';
import assert from 'node:assert/strict';
import { num, withUnit, int, duration, unitText } from '../../../web/src/format.js';

test('num: significant digits, powers of ten outside [1e-3, 1e5), a dash for no number', () => {
  assert.equal(num(2.71828, 3), '2.72');
  assert.equal(num(0), '0');
  assert.equal(num(2e-8, 3), '2 × 10⁻⁸');
  assert.equal(num(null), '–');
  assert.equal(num('x'), '–');
});

test('withUnit leaves the unit off a missing number', () => {
  assert.equal(withUnit(1.5, 'MPa'), '1.5 MPa');
  assert.equal(withUnit(undefined, 'MPa'), '–');
});

test('int and duration', () => {
  assert.equal(int(12345.6), '12,346');
  assert.equal(duration(0.25), '250 ms');
  assert.equal(duration(75), '1 min 15 s');
  assert.equal(duration(7260), '2 h 1 min');
});

test('unit names as a reader writes them', () => {
  assert.equal(unitText('kg/m3'), 'kg/m³');
  assert.equal(unitText('-'), '');
});
