// New job: the leading fields of the table (the question: saturation, viscosity, strain
// rate; boundary, seed, specimen size) with their units and the paper's values, every other
// field in collapsed groups; presets for the paper's cases fill the form. The API checks the
// values; a refusal is shown at the field it names.
import { api } from '../api.js';
import { h, clear, note } from '../dom.js';
import { parameterFields, parameterPage, parameterTable, showFormPage, presetList, presetButtons } from '../params.js';

export function newJob(root) {
  return parameterPage(root, 'New job', [parameterTable(), presetList().catch(() => [])], render);
}

function render(root, table, presets) {
  const fields = parameterFields(table, 'job');
  const presetBar = presetButtons(presets, (p) => { fields.clearErrors(); fields.setValues(p.params); }, 'job');
  const kind = h('select', { id: 'job-kind', name: 'kind' },
    h('option', { value: 'tension' }, 'tension (uniaxial tension test)'),
    h('option', { value: 'permeability' }, 'permeability (rigid specimen, Darcy)'));
  const formError = h('div', { 'aria-live': 'assertive' });
  const submit = h('button', { type: 'submit', class: 'primary', id: 'job-submit' }, 'Submit job');
  const form = h('form', { id: 'job-form', novalidate: true, onsubmit: onSubmit },
    presetBar,
    h('div', { class: 'field' }, h('label', { for: 'job-kind' }, 'Kind'), kind),
    fields.element,
    formError,
    h('p', { class: 'actions' }, submit, h('button', { type: 'reset', onclick: () => { fields.clearErrors(); clear(formError); setTimeout(fields.updateCounts); } }, 'Reset to defaults')));

  showFormPage(root, 'New job',
    ['Defaults are the paper’s (Table 1 and the model notes): a 50 × 50 mm specimen of about 1,600 spheres. The fields this service’s question turns on come first; the rest are in the groups below, closed, each saying how many of its fields you changed. Only the fields you change are sent. Saturation 0 runs pure DEM; above 0 the pore fluid is coupled in. The saturation series is a study: ', h('a', { href: '#/studies/new' }, 'New study'), '.'],
    form);

  async function onSubmit(e) {
    e.preventDefault();
    fields.clearErrors();
    clear(formError);
    submit.disabled = true;
    submit.textContent = 'Submitting…';
    try {
      const body = { ...fields.values() };
      if (kind.value !== 'tension') body.kind = kind.value;
      const job = await api.createJob(body);
      location.hash = `#/jobs/${job.id}`;
    } catch (err) {
      const shown = err.field && fields.showError(err.field.replace(/^params\./, ''), err.message);
      if (shown) fields.fieldInput(err.field.replace(/^params\./, '')).focus();
      clear(formError, note(shown ? `Not submitted: ${err.message}` : `Not submitted: ${err.message}`, 'error'));
    } finally {
      submit.disabled = false;
      submit.textContent = 'Submit job';
    }
  }
}
