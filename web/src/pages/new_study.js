// New study: base parameters plus sweep axes (saturation, strain rate, seed, liquid
// viscosity). The count of jobs the cartesian product will create is shown as you type.
import { api } from '../api.js';
import { h, clear, note } from '../dom.js';
import { parameterFields, parameterTable } from '../params.js';
import { unitText } from '../format.js';

export const SWEEP_AXES = [
  { name: 'saturation', example: '0, 0.3, 0.5, 0.7, 1.0', help: 'initial liquid fraction alpha_q (0 = dry)' },
  { name: 'strain_rate_per_s', example: '0.01, 1.0', help: 'quasi-static 0.01, dynamic 1.0' },
  { name: 'seed', example: '1, 2, 3', help: 'specimen seeds, for the spread over specimens' },
  { name: 'liquid_viscosity_pa_s', example: '1.002e-3, 5.01e-4', help: 'liquid viscosity mu_q' },
];

// "0, 0.3 1.0" -> [0, 0.3, 1]; text that is no number is kept so the API names it.
export function parseList(text) {
  return text.split(/[\s,;]+/).filter(Boolean).map((t) => (Number.isFinite(Number(t)) ? Number(t) : t));
}

export function newStudy(root) {
  clear(root, h('h1', { tabindex: '-1' }, 'New study'), note('Loading the parameter table…'));
  let alive = true;
  parameterTable().then((table) => { if (alive) render(root, table); })
    .catch((e) => { if (alive) clear(root, h('h1', null, 'New study'), note(`Could not load the parameters: ${e.message}`, 'error')); });
  return () => { alive = false; };
}

function render(root, table) {
  const byName = new Map(table.map((f) => [f.name, f]));
  const axes = new Map();
  const count = h('output', { id: 'study-count', for: SWEEP_AXES.map((a) => `sweep-${a.name}`).join(' '), 'aria-live': 'polite' });
  const axisRows = SWEEP_AXES.filter((a) => byName.has(a.name)).map((a) => {
    const f = byName.get(a.name);
    const id = `sweep-${a.name}`;
    const input = h('input', { id, name: a.name, type: 'text', autocomplete: 'off', placeholder: `e.g. ${a.example}`,
      'aria-describedby': `${id}-hint ${id}-error`, oninput: updateCount });
    const err = h('p', { class: 'field-error', id: `${id}-error`, 'aria-live': 'polite' });
    axes.set(a.name, { input, err });
    const unit = unitText(f.unit);
    return h('div', { class: 'field', 'data-field': `sweep.${a.name}` },
      h('label', { for: id }, h('code', null, a.name), unit ? h('span', { class: 'unit' }, ` [${unit}]`) : null),
      input,
      h('p', { class: 'hint', id: `${id}-hint` }, `${a.help}. Values separated by commas or spaces; empty = the base value (${String(f.default)}).`),
      err);
  });
  const fields = parameterFields(table, 'base', { onInput: updateCount });
  const formError = h('div', { 'aria-live': 'assertive' });
  const submit = h('button', { type: 'submit', class: 'primary', id: 'study-submit' }, 'Create study');
  const form = h('form', { id: 'study-form', novalidate: true, onsubmit: onSubmit },
    h('fieldset', { class: 'sweep' }, h('legend', null, 'Sweep axes (cartesian product)'), axisRows,
      h('p', { class: 'count-line' }, count)),
    h('h2', null, 'Base parameters'),
    h('p', { class: 'hint' }, 'Every job of the study starts from these; the swept fields replace their base value.'),
    fields.element,
    formError,
    h('p', { class: 'actions' }, submit));

  clear(root,
    h('h1', { tabindex: '-1' }, 'New study'),
    h('p', { class: 'lede' }, 'A study runs every combination of the sweep values (for the paper’s Figs. 9 and 10: saturation 0, 0.3, 0.5, 0.7, 1.0 at both rates, several seeds) and summarises f_t, the strain at the peak and E with their spread over the seeds.'),
    form);
  updateCount();

  function sweep() {
    const out = {};
    for (const [name, { input }] of axes) {
      const list = parseList(input.value);
      if (list.length) out[name] = list;
    }
    return out;
  }

  function updateCount() {
    const s = sweep();
    const parts = Object.entries(s).map(([k, v]) => `${v.length} ${k}`);
    const n = Object.values(s).reduce((a, v) => a * v.length, 1);
    count.value = `This study will create ${n} job${n === 1 ? '' : 's'}${parts.length ? ` (${parts.join(' × ')})` : ' (no axis yet: one job at the base values)'}.`;
    count.dataset.jobs = String(n);
    // A swept field's base value is not used: show that at the base field.
    for (const name of axes.keys()) {
      const input = fields.fieldInput(name);
      if (input) { input.disabled = name in s; input.title = name in s ? 'swept: the values come from the sweep axis above' : ''; }
    }
    submit.textContent = `Create study (${n} job${n === 1 ? '' : 's'})`;
  }

  function showError(field, message) {
    const name = field.replace(/^(base|sweep)\./, '');
    if (field.startsWith('sweep') || (!field.startsWith('base.') && axes.has(name) && axes.get(name).input.value.trim())) {
      const a = axes.get(name);
      if (a) { a.err.textContent = message; a.input.setAttribute('aria-invalid', 'true'); a.input.focus(); return true; }
      if (field === 'sweep') { const first = [...axes.values()][0]; first.err.textContent = message; return true; }
    }
    if (fields.showError(name, message)) { fields.fieldInput(name).focus(); return true; }
    return false;
  }

  async function onSubmit(e) {
    e.preventDefault();
    fields.clearErrors();
    for (const { input, err } of axes.values()) { err.textContent = ''; input.removeAttribute('aria-invalid'); }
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
