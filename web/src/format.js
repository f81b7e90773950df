// Number and unit formatting, so every page shows the same readable units.

export function num(v, digits = 3) {
  if (v === undefined || v === null || v === '' || Number.isNaN(Number(v))) return '–';
  const x = Number(v);
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e5 || a < 1e-3) {
    const [m, e] = x.toExponential(Math.max(0, digits - 1)).split('e');
    return `${Number(m)} × 10${superscript(Number(e))}`;
  }
  return Number(x.toPrecision(digits)).toString();
}

export function withUnit(v, unit, digits = 3) {
  const s = num(v, digits);
  if (s === '–' || !unit || unit === '-') return s;
  return `${s} ${unit}`;
}

export function int(v) {
  if (v === undefined || v === null || Number.isNaN(Number(v))) return '–';
  return Math.round(Number(v)).toLocaleString('en-US');
}

export function duration(seconds) {
  if (seconds === undefined || seconds === null || !Number.isFinite(Number(seconds))) return '–';
  let s = Math.max(0, Number(seconds));
  if (s < 1) return `${(s * 1000).toFixed(0)} ms`;
  if (s < 60) return `${s.toFixed(1)} s`;
  const m = Math.floor(s / 60); s = Math.round(s % 60);
  if (m < 60) return `${m} min ${s} s`;
  return `${Math.floor(m / 60)} h ${m % 60} min`;
}

export function time(ts) {
  if (!ts) return '–';
  const d = typeof ts === 'number' ? new Date(ts < 1e12 ? ts * 1000 : ts) : new Date(ts);
  if (Number.isNaN(d.getTime())) return String(ts);
  return d.toLocaleString('en-GB', { hour12: false });
}

// Unit names as the parameter table writes them, shown the way a reader expects.
const UNIT_TEXT = { 'kg/m3': 'kg/m³', 'Pa s': 'Pa·s', 'deg': '°', '1/s': '1/s', '-': '' };
export function unitText(u) {
  return u in UNIT_TEXT ? UNIT_TEXT[u] : (u || '');
}

const SUP = { '-': '⁻', 0: '⁰', 1: '¹', 2: '²', 3: '³', 4: '⁴', 5: '⁵', 6: '⁶', 7: '⁷', 8: '⁸', 9: '⁹' };
function superscript(n) {
  return String(n).split('').map((c) => SUP[c] ?? c).join('');
}
