// New study: the sweep first (per axis a field of the table and its values, as a list or a
// range with a step; the job count shown before anything is sent), then the base
// parameters led by the table's primary fields, the rest collapsed. Presets for the
// paper's cases fill both.
import { api } from '../api.js';
import { h, clear, note } from '../dom.js';
import {
  baseParametersAndSubmit, parameterFields, parameterPage, parameterTable, showFormPage, presetList, presetButtons,
  primaryFields,
} from '../params.js';
import { unitText } from '../format.js';
import { parseList, expandRange, jobCount } from '../sweep.js';

export function newStudy(root) {
  return parameterPage(root, 'New study', [parameterTable(), presetList().catch(() => [])], render);
}

function render(root, table, presets) {
  const byName = new Map(table.map((f) => [f.name, f]));
  // Any field can be swept: the leading ones first, then the table's order.
  const lead = primaryFields(table);
  const sweepable = [...lead, ...table.filter((f) => !f.primary)];
  const axes = [];
  let nextAxis = 0;
  const axisList = h('div', { class: 'axes', id: 'sweep-axes' });
  const count = h('output', { id: 'study-count', 'aria-live': 'polite' });
  const fields = parameterFields(table, 'base', { onInput: updateCount });
  const formError = h('div', { 'aria-live': 'assertive' });
  const submit = h('button', { type: 'submit', class: 'primary', id: 'study-submit' }, 'Create study');
  const addButton = h('button', { type: 'button', id: 'sweep-add', onclick: () => { addAxis(); updateCount(); } }, 'Add an axis');
  const form = h('form', { id: 'study-form', novalidate: true, onsubmit: onSubmit },
    presetButtons(presets, applyPreset, 'study'),
    h('fieldset', { class: 'sweep' }, h('legend', null, 'Sweep (every combination of the axes’ values)'),
      axisList, h('p', { class: 'actions' }, addButton), h('p', { class: 'count-line' }, count)),
    baseParametersAndSubmit('Every job of the study starts from these; a swept field takes its values from its axis.',
      fields, formError, submit));

  showFormPage(root, 'New study',
    'A study runs every combination of the sweep values (for the paper’s Figs. 9 and 10: saturation 0, 0.3, 0.5, 0.7, 1.0 at both rates, several seeds) and summarises f_t, the strain at the peak and E with their spread over the seeds.',
    form);
  addAxis('saturation');
  updateCount();

  // One axis: field, list or range, the values; its own count of values.
  function addAxis(name = '', values = null) {
    const i = nextAxis++;
    const id = `sweep-${i}`;
    const field = h('select', { id: `${id}-field`, 'aria-label': `field of axis ${i + 1}`, onchange: changed },
      h('option', { value: '' }, '(choose a field)'),
      sweepable.map((f) => h('option', { value: f.name, selected: f.name === name },
        `${f.name}${f.unit ? ` [${unitText(f.unit)}]` : ''}`)));
    const mode = h('select', { id: `${id}-mode`, 'aria-label': `values of axis ${i + 1} as`, onchange: changed },
      h('option', { value: 'list' }, 'list'), h('option', { value: 'range' }, 'range'));
    const list = h('input', { id: `${id}-values`, type: 'text', autocomplete: 'off', 'aria-label': `values of axis ${i + 1}`,
      'aria-describedby': `${id}-hint ${id}-error`, oninput: updateCount });
    const num = (part) => h('input', { id: `${id}-${part}`, type: 'text', inputmode: 'decimal', autocomplete: 'off', size: 8,
      'aria-label': `${part} of axis ${i + 1}`, oninput: updateCount });
    const from = num('from'), to = num('to'), step = num('step');
    const rangeBox = h('span', { class: 'range-inputs', hidden: true }, 'from ', from, ' to ', to, ' step ', step);
    const hint = h('p', { class: 'hint', id: `${id}-hint` });
    const err = h('p', { class: 'field-error', id: `${id}-error`, 'aria-live': 'polite' });
    const remove = h('button', { type: 'button', class: 'small', 'aria-label': `Remove axis ${i + 1}`, onclick: () => {
      axes.splice(axes.indexOf(axis), 1);
      el.remove();
      updateCount();
    } }, 'Remove');
    const el = h('div', { class: 'field axis', 'data-axis': i }, h('div', { class: 'axis-line' }, field, mode, list, rangeBox, remove), hint, err);
    const axis = { field, mode, list, from, to, step, err, hint, el,
      values() {
        if (!field.value) return null;
        if (mode.value === 'range') return expandRange(from.value, to.value, step.value);
        const v = parseList(list.value);
        return v.length ? v : null;
      } };
    if (values) list.value = values.join(', ');
    axes.push(axis);
    axisList.append(el);
    changed();

    function changed() {
      const f = byName.get(field.value);
      const numeric = f && !f.choices;
      if (!numeric) mode.value = 'list';
      mode.disabled = !numeric;
      rangeBox.hidden = mode.value !== 'range';
      list.hidden = mode.value === 'range';
      list.placeholder = f?.choices ? f.choices.join(', ') : f?.paper ? `the paper: ${f.paper}` : 'values, e.g. 1, 2, 3';
      hint.textContent = !f ? 'Choose the field to sweep.'
        : `${f.description.replace(/\.?$/, '.')} ${mode.value === 'range' ? 'From, to (included) and step' : 'Values separated by commas or spaces'}; empty = the base value (${String(f.default)}).`;
      updateCount();
    }
  }

  function sweep() {
    const out = {};
    for (const a of axes) {
      const v = a.values();
      if (v) out[a.field.value] = (out[a.field.value] || []).concat(v);
    }
    return out;
  }

  function updateCount() {
    const s = sweep();
    const parts = Object.entries(s).map(([k, v]) => `${v.length} ${k}`);
    const n = jobCount(s);
    count.value = `This study will create ${n} job${n === 1 ? '' : 's'}${parts.length ? ` (${parts.join(' × ')})` : ' (no axis yet: one job at the base values)'}.`;
    count.dataset.jobs = String(n);
    for (const a of axes) {
      const bad = a.field.value && a.mode.value === 'range' && [a.from, a.to, a.step].every((x) => x.value.trim()) && !a.values();
      // The form's own message about a range; the API's refusal stays until the next submit.
      if (bad) { a.err.textContent = 'Not a range: from ≤ to, a step above 0, at most 10,000 values.'; a.err.dataset.source = 'range'; }
      else if (a.err.dataset.source === 'range') { a.err.textContent = ''; delete a.err.dataset.source; }
    }
    // A swept field's base value is not used: say so at the base field.
    for (const f of table) {
      const input = fields.fieldInput(f.name);
      if (input) { input.disabled = f.name in s; input.title = f.name in s ? 'swept: the values come from the sweep above' : ''; }
    }
    submit.textContent = `Create study (${n} job${n === 1 ? '' : 's'})`;
  }

  function applyPreset(p) {
    fields.clearErrors();
    fields.setValues(p.params);
    for (const a of [...axes]) a.el.remove();
    axes.length = 0;
    nextAxis = 0;
    const entries = Object.entries(p.sweep);
    if (!entries.length) addAxis();
    for (const [name, values] of entries) addAxis(name, values);
    updateCount();
  }

  function showError(field, message) {
    const name = field.replace(/^(base|sweep)\./, '');
    if (field.startsWith('sweep')) {
      const a = axes.find((x) => x.field.value === name) || axes[0];
      if (a) { a.err.textContent = message; a.err.dataset.source = 'api'; (a.mode.value === 'range' ? a.from : a.list).focus(); return true; }
    }
    if (fields.showError(name, message)) { fields.fieldInput(name).focus(); return true; }
    return false;
  }

  async function onSubmit(e) {
    e.preventDefault();
    fields.clearErrors();
    for (const a of axes) a.err.textContent = '';
    clear(formError);
    submit.disabled = true;
    try {
      // A swept field takes its values from the sweep only (the API refuses it in both).
      const sw = sweep();
      const base = fields.values();
      for (const k of Object.keys(sw)) delete base[k];
      const study = await api.createStudy({ base, sweep: sw });
      location.hash = `#/studies/${study.id}`;
    } catch (err) {
      showError(err.field || '', err.message);
      clear(formError, note(`Not created: ${err.message}`, 'error'));
    } finally {
      submit.disabled = false;
      updateCount();
    }
  }
}
