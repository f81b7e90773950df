// New calibration: the targets (E, f_t, strain at peak, permeability: empty = not a
// target), the free parameters, the seeds to average over, the tolerance and the iteration
// limit, over base parameters. The API validates; its message is shown at the field it names.
import { api } from '../api.js';
import { h, clear, note } from '../dom.js';
import { baseParametersAndSubmit, parameterFields, parameterPage, parameterTable, showFormPage } from '../params.js';
import { unitText } from '../format.js';
import { parseList } from '../sweep.js';

export function newCalibration(root) {
  return parameterPage(root, 'New calibration', [parameterTable(), api.calibrationTable()], render);
}

function render(root, table, cal) {
  const byName = new Map(table.map((f) => [f.name, f]));
  const errors = new Map();
  const errorFor = (key) => {
    const p = h('p', { class: 'field-error', id: `cal-${key.replace(/[^a-z0-9_]/gi, '-')}-error`, 'aria-live': 'polite' });
    errors.set(key, p);
    return p;
  };

  const targetInputs = new Map();
  const targetRows = cal.targets.map((t) => {
    const id = `cal-target-${t.name}`;
    const input = h('input', { id, name: t.name, type: 'text', inputmode: 'decimal', autocomplete: 'off',
      placeholder: 'not a target', 'aria-describedby': `${id}-hint cal-targets-${t.name}-error` });
    targetInputs.set(t.name, input);
    return h('div', { class: 'field', 'data-field': `targets.${t.name}` },
      h('label', { for: id }, h('code', null, t.name), t.unit ? h('span', { class: 'unit' }, ` [${unitText(t.unit)}]`) : null),
      input,
      h('p', { class: 'hint', id: `${id}-hint` }, `${t.label}, the mean over the seeds (${t.kind} jobs). Empty: not a target.`),
      errorFor(`targets.${t.name}`));
  });

  const freeBoxes = new Map();
  const freeRows = cal.free.map((name, i) => {
    const id = `cal-free-${name}`;
    const f = byName.get(name) || {};
    const box = h('input', { id, type: 'checkbox', name: 'free', value: name, checked: i < 2 });
    freeBoxes.set(name, box);
    return h('div', { class: 'check' }, box,
      h('label', { for: id }, h('code', null, name), f.unit ? h('span', { class: 'unit' }, ` [${unitText(f.unit)}]`) : null,
        f.description ? h('span', { class: 'hint' }, ` ${f.description}`) : null));
  });

  const lim = cal.limits;
  const seeds = h('input', { id: 'cal-seeds', type: 'text', value: '1, 2, 3', autocomplete: 'off', 'aria-describedby': 'cal-seeds-hint' });
  const tolerance = h('input', { id: 'cal-tolerance', type: 'text', inputmode: 'decimal', value: '0.02', 'aria-describedby': 'cal-tolerance-hint' });
  const iterations = h('input', { id: 'cal-max_iterations', type: 'text', inputmode: 'numeric', value: String(lim.default_iterations ?? 12), 'aria-describedby': 'cal-max_iterations-hint' });
  const fields = parameterFields(table, 'calbase', { exclude: ['seed'] });
  const formError = h('div', { 'aria-live': 'assertive' });
  const submit = h('button', { type: 'submit', class: 'primary', id: 'calibration-submit' }, 'Start calibration');

  const form = h('form', { id: 'calibration-form', novalidate: true, onsubmit: onSubmit },
    h('fieldset', null, h('legend', null, 'Targets'), targetRows),
    h('fieldset', null, h('legend', null, 'Free parameters (start from the base values below)'), freeRows, errorFor('free')),
    h('fieldset', null, h('legend', null, 'Iteration'),
      h('div', { class: 'field' }, h('label', { for: 'cal-seeds' }, h('code', null, 'seeds')), seeds,
        h('p', { class: 'hint', id: 'cal-seeds-hint' }, `Specimens to average over, 1 to ${lim.max_seeds ?? 10}; each iteration runs one job per seed.`), errorFor('seeds')),
      h('div', { class: 'field' }, h('label', { for: 'cal-tolerance' }, h('code', null, 'tolerance')), tolerance,
        h('p', { class: 'hint', id: 'cal-tolerance-hint' }, `Relative: 0.02 = every target within 2 %; ${lim.min_tolerance ?? 0.001} – ${lim.max_tolerance ?? 0.5}.`), errorFor('tolerance')),
      h('div', { class: 'field' }, h('label', { for: 'cal-max_iterations' }, h('code', null, 'max_iterations')), iterations,
        h('p', { class: 'hint', id: 'cal-max_iterations-hint' }, `Stop after this many iterations; 1 – ${lim.max_iterations ?? 30}.`), errorFor('max_iterations'))),
    baseParametersAndSubmit('Every job of the calibration starts from these; the free parameters start at their value here. For quick iterations use the dynamic rate (strain_rate_per_s 1.0).',
      fields, formError, submit));

  showFormPage(root, 'New calibration',
    'A calibration varies the free micro-parameters until the specimen’s figures, averaged over the seeds, match the targets: each iteration is a study over the seeds, the next guess a Broyden step in log space. It stops within the tolerance, at the iteration limit, or when a target is out of reach, and says which.',
    form);

  function body() {
    const targets = {};
    for (const [name, input] of targetInputs) {
      const raw = input.value.trim();
      if (raw) targets[name] = Number.isFinite(Number(raw)) ? Number(raw) : raw;
    }
    const num = (el) => (Number.isFinite(Number(el.value.trim())) && el.value.trim() ? Number(el.value.trim()) : el.value.trim());
    return {
      base: fields.values(),
      free: [...freeBoxes].filter(([, b]) => b.checked).map(([n]) => n),
      targets, seeds: parseList(seeds.value), tolerance: num(tolerance), max_iterations: num(iterations),
    };
  }

  function showError(field, message) {
    if (field.startsWith('base.') && fields.showError(field.slice(5), message)) { fields.fieldInput(field.slice(5)).focus(); return; }
    // "seeds[1]", "free[0]": shown at the list's field.
    const key = field.replace(/\[\d+\]$/, '');
    const p = errors.get(key);
    if (p) { p.textContent = message; p.previousElementSibling?.setAttribute?.('aria-invalid', 'true'); }
  }

  async function onSubmit(e) {
    e.preventDefault();
    fields.clearErrors();
    for (const p of errors.values()) p.textContent = '';
    clear(formError);
    submit.disabled = true;
    try {
      const c = await api.createCalibration(body());
      location.hash = `#/calibrations/${c.id}`;
    } catch (err) {
      showError(err.field || '', err.message);
      clear(formError, note(`Not started: ${err.message}`, 'error'));
    } finally {
      submit.disabled = false;
    }
  }
}
