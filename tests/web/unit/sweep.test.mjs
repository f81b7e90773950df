import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseList, expandRange, jobCount } from '../../../web/src/sweep.js';

test('a list of values: commas or spaces; text that is no number is kept for the API to name', () => {
  assert.deepEqual(parseList('0, 0.3 1.0;2'), [0, 0.3, 1, 2]);
  assert.deepEqual(parseList('sealed, drained'), ['sealed', 'drained']);
  assert.deepEqual(parseList('  '), []);
});

test('a range includes both ends and rounds the steps', () => {
  assert.deepEqual(expandRange('0', '1', '0.5'), [0, 0.5, 1]);
  assert.deepEqual(expandRange(0, 0.3, 0.1), [0, 0.1, 0.2, 0.3]);
  assert.deepEqual(expandRange(1, 3, 2), [1, 3]);
  assert.deepEqual(expandRange(1, 2.5, 1), [1, 2]);
});

test('what is no range gives null', () => {
  assert.equal(expandRange('', 1, 0.5), null);
  assert.equal(expandRange(1, 0, 0.5), null);
  assert.equal(expandRange(0, 1, 0), null);
  assert.equal(expandRange(0, 1, 'x'), null);
  assert.equal(expandRange(0, 1e6, 1), null);
});

test('the job count is the product of the axes', () => {
  assert.equal(jobCount({}), 1);
  assert.equal(jobCount({ saturation: [0, 0.5, 1], seed: [1, 2] }), 6);
});
