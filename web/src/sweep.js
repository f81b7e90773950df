// A study's sweep as the study form builds it: per axis a field and either a list of values
// or a range (from, to, step). Pure functions, no DOM (tests/web/unit/sweep.test.mjs).

// "0, 0.3 1.0" -> [0, 0.3, 1]; text that is no number is kept so the API names it.
export function parseList(text) {
  return String(text).split(/[\s,;]+/).filter(Boolean).map((t) => (Number.isFinite(Number(t)) ? Number(t) : t));
}

// from, to, step -> [from, from + step, ..., <= to], each rounded to 12 significant digits
// (0.1 steps give 0.3, not 0.30000000000000004). null when the range is not one: a bound
// that is no number, a step <= 0, to < from, or more than `limit` values.
export function expandRange(from, to, step, limit = 10000) {
  const [a, b, d] = [from, to, step].map((v) => (String(v).trim() === '' ? NaN : Number(v)));
  if (![a, b, d].every(Number.isFinite) || d <= 0 || b < a) return null;
  const n = Math.floor((b - a) / d + 1e-9) + 1;
  if (n > limit) return null;
  return Array.from({ length: n }, (_, i) => Number((a + i * d).toPrecision(12)));
}

// Jobs of the cartesian product of the axes ({field: [values]}); 1 without an axis.
export function jobCount(sweep) {
  return Object.values(sweep).reduce((n, values) => n * values.length, 1);
}
