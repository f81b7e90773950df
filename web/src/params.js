// The parameter table from GET /api/v1/parameters, fetched once, and the form fields built
// from it: one labelled input per field with its unit, default, range and description.
// The table's `primary` fields (the question: saturation, viscosity, strain rate; the
// boundary, seed and specimen size) lead, open, with the paper's value; every other field
// sits in its group, collapsed, whose title says how many of its fields differ from the
// defaults. Validation is the API's: its message is shown at the field it names.
import { api } from './api.js';
import { h, clear, note } from './dom.js';
import { unitText, num } from './format.js';

let setPromise = null;
function parameterSet() {
  if (!setPromise) setPromise = api.parameterSet().catch((e) => { setPromise = null; throw e; });
  return setPromise;
}
// The fields of GET /api/v1/parameters, fetched once.
export const parameterTable = () => parameterSet().then((s) => s.fields);
// The paper's cases (GET /parameters "presets"): [{name, label, description, params, sweep}].
export const presetList = () => parameterSet().then((s) => s.presets);

// A form page that needs the parameter table: `title` and a loading note until every promise
// of `loads` has resolved, then render(root, ...their values); an error takes the note's
// place. Returns the page's cleanup, after which a late answer renders nothing.
export function parameterPage(root, title, loads, render) {
  clear(root, h('h1', { tabindex: '-1' }, title), note('Loading the parameter table…'));
  let alive = true;
  Promise.all(loads).then((values) => { if (alive) render(root, ...values); })
    .catch((e) => { if (alive) clear(root, h('h1', null, title), note(`Could not load the parameters: ${e.message}`, 'error')); });
  return () => { alive = false; };
}

// A new-item page once loaded: its title, the lede (text or nodes) that says what it makes,
// and the form.
export function showFormPage(root, title, lede, form) {
  clear(root, h('h1', { tabindex: '-1' }, title), h('p', { class: 'lede' }, lede), form);
}

// How a form over base parameters ends: their heading and `hint`, the fields, the line for
// the API's refusal and the submit button.
export function baseParametersAndSubmit(hint, fields, formError, submit) {
  return [h('h2', null, 'Base parameters'), h('p', { class: 'hint' }, hint), fields.element, formError,
    h('p', { class: 'actions' }, submit)];
}

// The leading fields, in the table's order (primary 1 first).
export function primaryFields(table, exclude = []) {
  return table.filter((f) => f.primary > 0 && !exclude.includes(f.name)).sort((a, b) => a.primary - b.primary);
}

// True when the text in a field's input is not its default (what values() would send).
export function differsFromDefault(spec, raw) {
  const text = String(raw).trim();
  if (spec.choices) return text !== String(spec.default);
  if (text === '' || text === String(spec.default)) return false;
  const v = Number(text);
  return !Number.isFinite(v) || spec.default === null || v !== Number(spec.default);
}

const GROUP_TITLES = {
  specimen: 'Specimen', contact: 'Contact law (Appendix A)', loading: 'Loading and run control',
  output: 'Output', fluid: 'Pore fluid (Appendix B)', permeability: 'Permeability test', other: 'Other',
};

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
  const sets = [];
  const counts = [];
  const row = (f, lead) => {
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
    input.addEventListener('input', () => { updateCounts(); if (onInput) onInput(); });
    input.addEventListener('change', updateCounts);
    const err = h('p', { class: 'field-error', id: errId, 'aria-live': 'polite' });
    inputs.set(f.name, { input, err, spec: f });
    const unit = unitText(f.unit);
    return h('div', { class: lead ? 'field lead' : 'field', 'data-field': f.name },
      h('label', { for: id }, h('code', null, f.name), unit ? h('span', { class: 'unit' }, ` [${unit}]`) : null),
      input,
      h('p', { class: 'hint', id: hintId }, f.description.replace(/\.?$/, '.'),
        lead && f.paper ? h('span', { class: 'paper' }, ` The paper: ${f.paper}.`) : null,
        h('span', { class: 'range' }, ` Default ${defaultText(f, unit)}; ${rangeText(f)}.`)),
      err);
  };

  const lead = primaryFields(table, exclude);
  if (lead.length) {
    sets.push(h('fieldset', { class: 'lead-fields', 'data-group': 'primary' },
      h('legend', null, 'The question and the specimen'), lead.map((f) => row(f, true))));
  }
  const leadNames = lead.map((f) => f.name);
  for (const [group, fields] of fieldGroups(table, [...exclude, ...leadNames])) {
    const title = GROUP_TITLES[group] || group;
    const count = h('span', { class: 'count' });
    counts.push({ count, fields });
    sets.push(h('details', { class: 'group', 'data-group': group },
      h('summary', null, title, count),
      h('fieldset', null, h('legend', { class: 'visually-hidden' }, title), ...fields.map((f) => row(f, false)))));
  }

  // "(9 fields, 2 differ from the defaults)" on each collapsed group.
  function updateCounts() {
    for (const { count, fields } of counts) {
      const n = fields.filter((f) => differsFromDefault(f, inputs.get(f.name).input.value)).length;
      count.textContent = ` (${fields.length} field${fields.length === 1 ? '' : 's'}${n ? `, ${n} differ${n === 1 ? 's' : ''} from the defaults` : ', all at the defaults'})`;
      count.dataset.differ = String(n);
    }
  }
  updateCounts();

  return {
    element: h('div', { class: 'param-fields' }, sets),
    fieldInput: (name) => inputs.get(name)?.input,
    // Fields whose value differs from the default: numbers as numbers, text that is no
    // number sent as typed so that the API names the mistake.
    values() {
      const out = {};
      for (const [name, { input, spec }] of inputs) {
        if (input.disabled) continue;
        const raw = input.value.trim();
        if (!differsFromDefault(spec, raw)) continue;
        if (spec.choices) { out[name] = raw; continue; }
        const v = Number(raw);
        out[name] = Number.isFinite(v) ? v : raw;
      }
      return out;
    },
    // Every field back to its default, then `values` (a preset) over them.
    setValues(values) {
      for (const { input, spec } of inputs.values()) {
        input.value = spec.default === undefined || spec.default === null ? '' : String(spec.default);
      }
      for (const [name, v] of Object.entries(values || {})) {
        const e = inputs.get(name);
        if (e) e.input.value = v === null ? '' : String(v);
      }
      updateCounts();
      if (onInput) onInput();
    },
    updateCounts,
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

// Preset buttons (the paper's cases) that call onPick(preset); `only`: which kinds to offer
// ('job': the presets without a sweep; 'study': all).
export function presetButtons(presets, onPick, only = 'study') {
  const list = presets.filter((p) => only === 'study' || !Object.keys(p.sweep).length);
  if (!list.length) return null;
  return h('div', { class: 'presets', role: 'group', 'aria-label': 'The paper’s cases' },
    h('span', { class: 'presets-label' }, 'The paper’s cases: '),
    list.map((p) => h('button', { type: 'button', class: 'small preset', 'data-preset': p.name, title: p.description,
      onclick: () => onPick(p) }, p.label)));
}
