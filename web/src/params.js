// The parameter table from GET /api/v1/parameters, fetched once, and the form fields built
// from it: one labelled input per field with its unit, default, range and description,
// grouped as the table groups them. Validation is the API's: its message is shown at the
// field it names.
import { api } from './api.js';
import { h } from './dom.js';
import { unitText, num } from './format.js';

let tablePromise = null;
export function parameterTable() {
  if (!tablePromise) tablePromise = api.parameters().catch((e) => { tablePromise = null; throw e; });
  return tablePromise;
}

const GROUP_TITLES = {
  specimen: 'Specimen', contact: 'Contact law (Appendix A)', loading: 'Loading and run control',
  output: 'Output', fluid: 'Pore fluid (Appendix B)', permeability: 'Permeability test', other: 'Other',
};
const OPEN_GROUPS = new Set(['specimen', 'loading', 'fluid']);

export function rangeText(f) {
  if (f.choices) return `one of ${f.choices.join(', ')}`;
  if (f.min === undefined || f.max === undefined) return '';
  return `${num(f.min, 4)} – ${num(f.max, 4)}${f.unit ? ' ' + unitText(f.unit) : ''}${f.keyword ? ` or "${f.keyword}"` : ''}`;
}

// Builds the fields of `table` into fieldsets. idPrefix keeps ids unique when two forms
// share a page. Returns {element, values(), fieldInput(name), showError(name, message),
// clearErrors()}.
export function defaultText(f, unit) {
  if (f.default === undefined) return '–';
  if (f.default === null) return f.unset ? `unset (${f.unset})` : 'unset';
  return `${String(f.default)}${unit ? ' ' + unit : ''}`;
}

// The fields by group: each group once, in the order the table first names it (a field
// listed late, such as threads after the output fields, joins its group). [[group, fields]].
export function fieldGroups(table, exclude = []) {
  const groups = new Map();
  for (const f of table) {
    if (exclude.includes(f.name)) continue;
    if (!groups.has(f.group)) groups.set(f.group, []);
    groups.get(f.group).push(f);
  }
  return [...groups];
}

export function parameterFields(table, idPrefix, { exclude = [], onInput } = {}) {
  const inputs = new Map();
  const groups = fieldGroups(table, exclude);
  const sets = [];
  for (const [group, fields] of groups) {
    const rows = fields.map((f) => {
      const id = `${idPrefix}-${f.name}`;
      const hintId = `${id}-hint`, errId = `${id}-error`;
      let input;
      if (f.choices) {
        input = h('select', { id, name: f.name, 'aria-describedby': `${hintId} ${errId}` },
          f.choices.map((c) => h('option', { value: c, selected: String(f.default) === c }, c)));
      } else {
        input = h('input', {
          id, name: f.name, type: 'text', inputmode: f.type === 'integer' ? 'numeric' : 'decimal',
          // A nullable field left unset (default null) shows empty, with what applies then.
          value: f.default === undefined || f.default === null ? '' : String(f.default),
          placeholder: f.default === null && f.unset ? f.unset : '',
          autocomplete: 'off', spellcheck: 'false',
          'aria-describedby': `${hintId} ${errId}`, 'data-min': f.min, 'data-max': f.max,
        });
      }
      if (onInput) input.addEventListener('input', onInput);
      const err = h('p', { class: 'field-error', id: errId, 'aria-live': 'polite' });
      inputs.set(f.name, { input, err, spec: f });
      const unit = unitText(f.unit);
      return h('div', { class: 'field', 'data-field': f.name },
        h('label', { for: id }, h('code', null, f.name), unit ? h('span', { class: 'unit' }, ` [${unit}]`) : null),
        input,
        h('p', { class: 'hint', id: hintId }, f.description.replace(/\.?$/, '.'),
          h('span', { class: 'range' }, ` Default ${defaultText(f, unit)}; ${rangeText(f)}.`)),
        err);
    });
    const title = GROUP_TITLES[group] || group;
    sets.push(h('details', { class: 'group', open: OPEN_GROUPS.has(group), 'data-group': group },
      h('summary', null, title, h('span', { class: 'count' }, ` (${fields.length})`)),
      h('fieldset', null, h('legend', { class: 'visually-hidden' }, title), ...rows)));
  }

  return {
    element: h('div', { class: 'param-fields' }, sets),
    fieldInput: (name) => inputs.get(name)?.input,
    // Fields whose value differs from the default: numbers as numbers, text that is no
    // number sent as typed so that the API names the mistake.
    values() {
      const out = {};
      for (const [name, { input, spec }] of inputs) {
        const raw = input.value.trim();
        if (spec.choices) { if (raw !== String(spec.default)) out[name] = raw; continue; }
        if (raw === '' || raw === String(spec.default)) continue;
        const v = Number(raw);
        if (!Number.isFinite(v)) { out[name] = raw; continue; }
        if (spec.default === null || v !== Number(spec.default)) out[name] = v;
      }
      return out;
    },
    showError(name, message) {
      const e = inputs.get(name);
      if (!e) return false;
      e.err.textContent = message;
      e.input.setAttribute('aria-invalid', 'true');
      const det = e.input.closest('details');
      if (det) det.open = true;
      return true;
    },
    clearErrors() {
      for (const { input, err } of inputs.values()) { err.textContent = ''; input.removeAttribute('aria-invalid'); }
    },
  };
}
