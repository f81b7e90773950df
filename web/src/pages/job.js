// Job page: status and live progress, the summary figures, and the paper's figures for one
// run: stress-strain (Fig. 2), broken bonds (Figs. 7, 15), mean pore pressure and fluid
// speed (Figs. 16, 17, wet runs), the crack viewer (Figs. 3-6, 11-14), the force network
// at the peak (Fig. 8), the pore fluid (Fig. 18), and the downloads.
import { api, downloads } from '../api.js';
import * as adapt from '../adapt.js';
import { h, clear, note, progressBar, setProgress, statusBadge, section } from '../dom.js';
import { num, int, duration, time, withUnit } from '../format.js';
import * as live from '../live.js';
import { linePlot } from '../plots.js';
import { CrackViewer, ROLE_COLORS } from '../views/crack_viewer.js';
import { ForceView } from '../views/force_view.js';
import { FluidView } from '../views/fluid_view.js';
import { colorBar } from '../views/specimen_canvas.js';

const ACTIVE = new Set(['queued', 'running']);

const SUMMARY_FIELDS = [
  ['tensile_strength_mpa', 'Tensile strength fₜ', 'MPa', 4],
  ['strain_at_peak_percent', 'Strain at peak', '%', 4],
  ['elastic_modulus_gpa', 'Elastic modulus E', 'GPa', 4],
  ['broken_fraction_at_peak', 'Broken bonds at peak', '%', 3, 100],
  ['particles', 'Particles', '', 0],
  ['bonds', 'Bonds', '', 0],
  ['steps', 'Steps', '', 0],
  ['dt_s', 'DEM time step', 's', 3],
  ['dt_fluid_s', 'Fluid time step', 's', 3],
  ['wall_s', 'Wall time', 'duration'],
  ['achieved_porosity', 'Void fraction reached', '', 3],
  ['coordination_number', 'Coordination number', '', 3],
  ['stop_reason', 'Stopped by', 'text'],
  ['mean_pressure_max_mpa', 'Mean pore pressure, max', 'MPa', 6],
  ['mean_pressure_min_mpa', 'Mean pore pressure, min', 'MPa', 6],
  ['mean_fluid_speed_max_m_s', 'Mean fluid speed, max', 'm/s', 3],
  ['max_fluid_speed_at_peak_m_s', 'Max fluid speed at peak', 'm/s', 3],
  ['liquid_mass_drift_rel', 'Liquid mass drift (relative)', '', 3],
  ['gas_mass_drift_rel', 'Gas mass drift (relative)', '', 3],
  ['water_mass_drift_rel', 'Water mass drift, liquid + vapour (relative)', '', 3],
  ['cavitated_fraction_max', 'Pore volume holding vapour, max', '%', 3, 100],
  ['vapour_mass_max_rel', 'Vapour mass, max (relative to the water)', '', 3],
  ['remeshes', 'Remeshes', '', 0],
  ['wall_dem_s', 'Wall time, DEM', 'duration'],
  ['wall_fluid_s', 'Wall time, fluid', 'duration'],
  ['wall_remesh_s', 'Wall time, remeshing', 'duration'],
];
const FLUID_SUMMARY = new Set(['dt_fluid_s', 'mean_pressure_max_mpa', 'mean_pressure_min_mpa', 'mean_fluid_speed_max_m_s',
  'max_fluid_speed_at_peak_m_s', 'liquid_mass_drift_rel', 'gas_mass_drift_rel', 'water_mass_drift_rel',
  'cavitated_fraction_max', 'vapour_mass_max_rel', 'remeshes', 'wall_fluid_s', 'wall_remesh_s']);

export function jobPage(root, id) {
  const st = {
    job: null, curve: null, livePts: { strain: [], stress: [] }, snapshots: [], snaps: new Map(),
    plots: {}, views: {}, alive: true, curveBusy: false, finishedLoaded: false,
  };
  const head = h('div', { class: 'job-head' });
  const body = h('div', { class: 'job-body' });
  clear(root, h('h1', { tabindex: '-1' }, `Job #${id}`), head, body);

  const cleanups = [];
  const fail = (where, e) => note(`${where}: ${e.message}`, 'error');

  async function start() {
    try {
      st.job = await api.job(id);
    } catch (e) {
      clear(head, e.status === 404 ? note(`There is no job #${id}.`, 'error') : fail('Could not load the job', e));
      return;
    }
    if (!st.alive) return;
    renderHead();
    buildBody();
    loadResults();
  }

  // --- header: status, progress, summary, parameters, downloads -------------------------
  let bar, facts, summaryBox, errBox, cancelBtn;
  function renderHead() {
    const j = st.job;
    bar = progressBar(j.progress.fraction, `progress of job ${j.id}`);
    facts = h('p', { class: 'facts', 'aria-live': 'polite' });
    errBox = h('div');
    cancelBtn = h('button', { type: 'button', id: 'cancel-job', onclick: cancel }, 'Cancel job');
    summaryBox = h('div', { class: 'summary' });
    const wet = Number(j.params.saturation) > 0;
    clear(head,
      h('div', { class: 'status-line' }, h('span', { id: 'job-status' }, statusBadge(j.status, j.stalled)), ' ',
        h('span', { class: 'kind' }, `${j.kind}, ${wet ? `wet (saturation ${num(j.params.saturation)})` : 'dry'}, strain rate ${num(j.params.strain_rate_per_s)} 1/s, seed ${j.params.seed ?? '–'}`),
        j.study_id != null ? h('span', null, ' · part of ', h('a', { href: `#/studies/${j.study_id}` }, `study #${j.study_id}`)) : null,
        j.reused_from != null ? h('span', null, ' · result reused from ', h('a', { href: `#/jobs/${j.reused_from}` }, `job #${j.reused_from}`)) : null),
      h('div', { class: 'progress-line' }, bar, facts, cancelBtn),
      errBox,
      summaryBox,
      h('details', { class: 'params' }, h('summary', null, 'Parameters of this job'), paramsTable(j.params)),
      j.kind !== 'tension' ? null : h('p', { class: 'downloads', id: 'downloads' }, 'Downloads: ',
        h('a', { href: downloads.curveCsv(j.id), download: `job-${j.id}-curve.csv` }, 'curve (CSV)'), ' · ',
        h('a', { href: downloads.curveJson(j.id), download: `job-${j.id}-curve.json` }, 'curve (JSON)'), ' · ',
        h('a', { href: downloads.breaks(j.id), download: `job-${j.id}-breaks.json` }, 'bond breaks (JSON)'), ' · ',
        h('a', { href: downloads.resultH5(j.id), download: `job-${j.id}.h5` }, 'result (HDF5)')));
    updateHead();
  }

  function updateHead() {
    const j = st.job;
    const p = j.progress;
    setProgress(bar, j.status === 'succeeded' ? 1 : p.fraction);
    clear(head.querySelector('#job-status'), statusBadge(j.status, j.stalled));
    // A finished job's figures are in its summary; its last progress report may be stale.
    const showProgress = ACTIVE.has(j.status) || !j.summary;
    facts.textContent = [
      showProgress ? `strain ${num(p.strain_percent, 4)} %` : null,
      showProgress ? `stress ${num(p.stress_mpa, 4)} MPa` : null,
      showProgress && p.steps != null ? `${int(p.steps)} steps` : null,
      ACTIVE.has(j.status) && p.steps_per_s ? `${int(p.steps_per_s)} steps/s` : null,
      j.status === 'running' && p.eta_s ? `about ${duration(p.eta_s)} left` : null,
      j.finished_at ? `finished ${time(j.finished_at)}` : j.started_at ? `started ${time(j.started_at)}` : `submitted ${time(j.created_at)}`,
    ].filter(Boolean).join(' · ');
    cancelBtn.hidden = !ACTIVE.has(j.status);
    clear(errBox, j.error ? note(`${j.status === 'cancelled' ? 'Cancelled' : 'Failed'}: ${j.error}`, 'error') : null);
    renderSummary();
  }

  function renderSummary() {
    const s = st.job.summary;
    if (!s) { clear(summaryBox, ACTIVE.has(st.job.status) ? null : note('No summary figures for this job.', 'empty')); return; }
    const wet = Number(st.job.params.saturation) > 0;
    const known = new Set(SUMMARY_FIELDS.map((f) => f[0]));
    const items = SUMMARY_FIELDS.filter(([k]) => s[k] !== undefined && (wet || !FLUID_SUMMARY.has(k))).map(([k, label, unit, digits, factor]) => {
      let v = s[k];
      let text;
      if (unit === 'text') text = String(v);
      else if (unit === 'duration') text = duration(v);
      else if (digits === 0) text = int(v);
      else text = withUnit(Number(v) * (factor || 1), unit, digits);
      return [label, text, k];
    });
    for (const [k, v] of Object.entries(s)) {
      if (!known.has(k) && (typeof v === 'number' || typeof v === 'string')) items.push([k, typeof v === 'number' ? num(v, 4) : v, k]);
    }
    clear(summaryBox, h('dl', { class: 'figures', id: 'summary' },
      items.map(([label, text, k]) => h('div', { 'data-key': k }, h('dt', null, label), h('dd', null, text)))));
  }

  async function cancel() {
    cancelBtn.disabled = true;
    try { await api.cancelJob(id); st.job = await api.job(id); updateHead(); } catch (e) { clear(errBox, fail('Cancel failed', e)); }
    cancelBtn.disabled = false;
  }

  // --- figures ---------------------------------------------------------------------------
  let curveNote, brokenNote, crackBox, forceBox, fluidBox, fluidSec, wetSecs;
  function buildBody() {
    if (st.job.kind !== 'tension') {
      clear(body, note(`A ${st.job.kind} job reports its figures in the summary above; it records no curve or snapshots.`, 'empty'));
      return;
    }
    const wet = Number(st.job.params.saturation) > 0;
    const stressSec = section('Stress against strain', 'Fig. 2');
    const brokenSec = section('Broken bonds against strain', 'Figs. 7, 15');
    curveNote = h('div'); brokenNote = h('div');
    stressSec.append(curveNote); brokenSec.append(brokenNote);
    st.plots.stress = linePlot(stressSec, {
      label: 'Vertical normal stress σ_y [MPa] against vertical normal strain ε_y [%]',
      xLabel: 'ε_y [%]', yLabel: 'σ_y [MPa]', series: [{ label: 'σ_y [MPa]', color: '#1f4e9c' }],
    }, [[], []]);
    st.plots.broken = linePlot(brokenSec, {
      label: 'Relative number N of broken bonds [%] against strain ε_y [%]',
      xLabel: 'ε_y [%]', yLabel: 'N [%]',
      series: [{ label: 'all [%]', color: '#c0392b' }, { label: 'tension [%]', color: '#e67e22', dash: [6, 4] }, { label: 'shear [%]', color: '#8e44ad', dash: [2, 3] }],
    }, [[], [], [], []]);
    const plotsRow = h('div', { class: 'grid2' }, stressSec, brokenSec);
    wetSecs = [];
    let fluidRow = null;
    if (wet) {
      const pSec = section('Mean pore pressure against strain', 'Fig. 16');
      const vSec = section('Mean pore fluid speed against strain', 'Fig. 17');
      st.plots.pressure = linePlot(pSec, {
        label: 'Volume-weighted mean pore pressure [MPa] against strain [%]', xLabel: 'ε_y [%]', yLabel: 'p [MPa]',
        series: [{ label: 'mean p [MPa]', color: '#16a085' }],
      }, [[], []]);
      st.plots.speed = linePlot(vSec, {
        label: 'Mean and largest pore fluid speed [m/s] against strain [%]', xLabel: 'ε_y [%]', yLabel: 'mean v [m/s]', y2Label: 'max v [m/s]',
        series: [{ label: 'mean v [m/s]', color: '#2c3e50' }, { label: 'max v [m/s]', color: '#d35400', dash: [5, 3], scale: 'y2' }],
      }, [[], [], []]);
      fluidRow = h('div', { class: 'grid2' }, pSec, vSec);
      wetSecs.push(pSec, vSec);
    }
    crackBox = h('div', null, note('The crack viewer shows the snapshots once the run has finished.', 'empty'));
    forceBox = h('div', null, note('The force network is recorded at the peak; it appears once the run has finished.', 'empty'));
    const crackSec = section('Crack viewer', 'Figs. 3-6, 11-14', crackBox);
    const forceSec = section('Force network at the peak', 'Fig. 8', forceBox);
    const parts = [plotsRow, fluidRow, crackSec, forceSec];
    if (wet) {
      fluidBox = h('div', null, note('The pore-fluid view shows the snapshots once the run has finished.', 'empty'));
      fluidSec = section('Pore fluid', 'Fig. 18', fluidBox);
      parts.push(fluidSec);
    }
    clear(body, parts);
  }

  function plotCurve() {
    if (!st.plots.stress) return;
    const c = st.curve;
    let x, y;
    if (c && c.n) { x = c.strain_percent; y = c.stress_mpa; } else { x = st.livePts.strain; y = st.livePts.stress; }
    st.plots.stress.setData([x.slice(), y.slice()]);
    clear(curveNote, x.length ? null : note(ACTIVE.has(st.job.status) ? 'Waiting for the first points of the curve…' : 'This job has no curve.', 'empty'));
    if (!c || !c.n) return;
    const bonds = Number(st.job.summary?.bonds ?? c.bonds ?? NaN);
    const total = c.broken || new Array(c.n).fill(null);
    const pct = (arr) => (arr ? arr.map((v) => (Number.isFinite(bonds) && bonds > 0 ? (100 * v) / bonds : v)) : new Array(c.n).fill(null));
    st.plots.broken.setData([c.strain_percent, c.broken_fraction_percent || pct(total), pct(c.broken_tension), pct(c.broken_shear)]);
    clear(brokenNote, Number.isFinite(bonds) && bonds > 0 ? null : note('Bond count not known yet: the plot shows numbers of broken bonds, not percent.', 'info'));
    if (st.plots.pressure) {
      st.plots.pressure.setData([c.strain_percent, c.mean_pressure_mpa || new Array(c.n).fill(null)]);
      st.plots.speed.setData([c.strain_percent, c.mean_fluid_speed_m_s || new Array(c.n).fill(null), c.max_fluid_speed_m_s || new Array(c.n).fill(null)]);
    }
  }

  async function loadCurve() {
    if (st.curveBusy) return;
    st.curveBusy = true;
    try {
      const c = await api.curve(id);
      if (c.n) st.curve = c;
    } catch (e) {
      clear(curveNote, fail('Could not load the curve', e));
    } finally {
      st.curveBusy = false;
    }
    if (st.alive) plotCurve();
  }

  // Results are served once a job has succeeded (its result file is complete); until then
  // the progress reports draw the curve.
  async function loadResults() {
    if (st.job.kind !== 'tension') return;
    plotCurve();
    if (st.job.status !== 'succeeded') {
      if (!ACTIVE.has(st.job.status)) {
        const why = `No results: the job ${st.job.status}.`;
        for (const box of [crackBox, forceBox, fluidBox]) if (box) clear(box, note(why, 'empty'));
      }
      return;
    }
    st.finishedLoaded = true;
    await Promise.all([loadCurve(), loadSnapshotList()]);
    loadForceNetwork();
  }

  // --- snapshots: crack viewer and fluid view ------------------------------------------------
  let viewer, slider, sliderLabel, magIn;
  async function loadSnapshotList() {
    let list;
    try { list = await api.snapshots(id); } catch (e) {
      clear(crackBox, e.status === 404 ? note('This job has no snapshots.', 'empty') : fail('Could not load the snapshots', e));
      return;
    }
    if (!st.alive) return;
    if (!list.length) { clear(crackBox, note('This job recorded no snapshots.', 'empty')); return; }
    st.snapshots = list;
    if (!viewer) buildViewer();
  }

  async function getSnapshot(name) {
    if (st.snaps.has(name)) return st.snaps.get(name);
    // A snapshot that leaves out the specimen (radii, roles, bond table) borrows it from
    // the first snapshot.
    const p = api.snapshot(id, name).then(async (s) => {
      if ((!s.radius || !s.bondA || !s.x0) && st.snapshots.length && name !== st.snapshots[0].name) {
        adapt.mergeSpecimen(s, await getSnapshot(st.snapshots[0].name));
      }
      return s;
    });
    st.snaps.set(name, p);
    p.catch(() => st.snaps.delete(name));
    return p;
  }

  function buildViewer() {
    viewer = new CrackViewer();
    st.views.crack = viewer;
    const peak = st.snapshots.findIndex((s) => /peak/.test(s.label || s.name) && !/pre|post/.test(s.label || s.name));
    slider = h('input', { type: 'range', id: 'snap-slider', min: '0', max: String(st.snapshots.length - 1), step: '1',
      value: String(peak >= 0 ? peak : st.snapshots.length - 1), 'aria-describedby': 'snap-label', oninput: () => showSnap() });
    sliderLabel = h('output', { id: 'snap-label', for: 'snap-slider' });
    magIn = h('input', { type: 'number', id: 'magnification', min: '0', max: '100000', step: '10', value: '100',
      oninput: () => viewer.setMagnification(Number(magIn.value)) });
    const toggle = (key, label, on) => {
      const cb = h('input', { type: 'checkbox', id: `show-${key}`, checked: on, onchange: () => viewer.setShow(key, cb.checked) });
      return h('label', { class: 'check', for: `show-${key}` }, cb, ` ${label}`);
    };
    const sw = (color, text) => h('span', { class: 'swatch-item' }, h('span', { class: 'swatch', style: { background: color } }), text);
    clear(crackBox,
      h('div', { class: 'controls' },
        h('label', { for: 'snap-slider' }, 'Snapshot (strain)'), slider, sliderLabel,
        h('label', { for: 'magnification' }, 'Displacement magnification ×'), magIn,
        h('button', { type: 'button', class: 'small', onclick: () => { magIn.value = '0'; viewer.setMagnification(0); } }, 'Non-deformed (×0)'),
        toggle('particles', 'particles', true), toggle('bonds', 'bond network', false), toggle('broken', 'broken bonds', true)),
      h('p', { class: 'legend' }, sw(ROLE_COLORS.weak, 'weak (zero cohesion)'), sw(ROLE_COLORS.top, 'moved (top row)'),
        sw(ROLE_COLORS.bottom, 'blocked (bottom row)'), sw(ROLE_COLORS.other, 'other'), sw(ROLE_COLORS.bond, 'bond'), sw(ROLE_COLORS.broken, 'broken bond')),
      viewer.canvas,
      h('p', { class: 'hint' }, 'Wheel or + / − to zoom, drag or arrow keys to pan, 0 to fit (click the picture first). Magnification 0 shows the non-deformed specimen as in Figs. 5, 6 and 13, 14.'));
    cleanups.push(() => viewer.destroy());
    showSnap();
  }

  let snapSeq = 0;
  async function showSnap() {
    const meta = st.snapshots[Number(slider.value)];
    if (!meta) return;
    const seq = ++snapSeq;
    sliderLabel.value = `${meta.label || meta.name}: ε_y = ${num(meta.strain_percent, 4)} %, σ_y = ${num(meta.stress_mpa, 4)} MPa (loading…)`;
    try {
      const s = await getSnapshot(meta.name);
      if (seq !== snapSeq || !st.alive) return;
      viewer.setSnapshot(s);
      const broken = s.intact ? s.intact.length - s.intact.reduce((a, v) => a + v, 0) : null;
      sliderLabel.value = `${meta.label || meta.name}: ε_y = ${num(meta.strain_percent, 4)} %, σ_y = ${num(meta.stress_mpa, 4)} MPa` +
        (broken != null ? `, ${int(broken)} broken of ${int(s.intact.length)} bonds` : '') + ` · ${int(s.n)} particles`;
      if (fluidSec && !fluidView) buildFluid();
    } catch (e) {
      if (seq === snapSeq) sliderLabel.value = `${meta.name}: could not load (${e.message})`;
    }
  }

  // --- force network at the peak -------------------------------------------------------
  async function loadForceNetwork() {
    let net;
    try { net = await api.forceNetwork(id); } catch (e) {
      clear(forceBox, e.status === 404 ? note('This run recorded no force network.', 'empty') : fail('Could not load the force network', e));
      return;
    }
    if (!st.alive) return;
    const peakMeta = nearestSnapshot(net.strain_percent);
    let pos = null, bounds = null;
    if (peakMeta) {
      try {
        const s = await getSnapshot(peakMeta.name);
        pos = positionsOf(s);
        bounds = boundsOf(s);
      } catch (e) { clear(forceBox, fail('Could not load the particle positions', e)); return; }
    }
    const comp = new ForceView(+1, 'Compressive normal forces at the peak, line width by force');
    const tens = new ForceView(-1, 'Tensile normal forces at the peak, line width by force');
    st.views.compressive = comp; st.views.tensile = tens;
    const count = (sgn) => { let n = 0; for (const f of net.normal || []) if (f * sgn > 0) n++; return n; };
    clear(forceBox,
      h('p', { class: 'hint' }, `At ε_y = ${num(net.strain_percent, 4)} %. Line width grows with the normal force; the widest line is the largest force of its kind.`),
      h('div', { class: 'grid2' },
        h('figure', null, h('figcaption', null, 'a) Compressive forces'), comp.canvas),
        h('figure', null, h('figcaption', null, 'b) Tensile forces'), tens.canvas)));
    comp.setNetwork(net, pos, bounds);
    tens.setNetwork(net, pos, bounds);
    const [fc, ft] = [comp.maxForce, tens.maxForce];
    forceBox.querySelectorAll('figcaption')[0].textContent = `a) Compressive forces: ${int(count(1))} interactions, largest ${withUnit(fc, 'N')}`;
    forceBox.querySelectorAll('figcaption')[1].textContent = `b) Tensile forces: ${int(count(-1))} interactions, largest ${withUnit(ft, 'N')}`;
    cleanups.push(() => { comp.destroy(); tens.destroy(); });
  }

  function nearestSnapshot(strain) {
    if (!st.snapshots.length) return null;
    const byLabel = st.snapshots.find((s) => (s.label || s.name) === 'peak' || /_peak$/.test(s.name));
    if (byLabel) return byLabel;
    let best = st.snapshots[0];
    for (const s of st.snapshots) if (Math.abs(s.strain_percent - strain) < Math.abs(best.strain_percent - strain)) best = s;
    return best;
  }

  // --- pore fluid --------------------------------------------------------------------
  let fluidView;
  function buildFluid() {
    fluidView = new FluidView();
    st.views.fluid = fluidView;
    const peak = nearestSnapshot(NaN);
    const withFluid = st.snapshots.filter((s) => s.fluid !== false);
    const sel = h('select', { id: 'fluid-snap', onchange: () => showFluid(sel.value) },
      withFluid.map((s) => h('option', { value: s.name, selected: s === peak }, `${s.label || s.name} (ε_y ${num(s.strain_percent, 4)} %)`)));
    const qty = h('select', { id: 'fluid-qty', onchange: () => { fluidView.setQuantity(qty.value); legend(); } },
      h('option', { value: 'pressure_mpa' }, 'pore pressure [MPa]'), h('option', { value: 'liquid_fraction' }, 'liquid fraction [-]'),
      h('option', { value: 'vapour_fraction' }, 'vapour fraction [-]'));
    const vec = h('input', { type: 'checkbox', id: 'fluid-vectors', checked: true, onchange: () => fluidView.setVectors(vec.checked) });
    const bar2 = h('div', { class: 'colorbar-box' });
    const info = h('p', { class: 'hint', 'aria-live': 'polite' });
    const legend = () => {
      const [lo, hi] = fluidView.range;
      const p = qty.value === 'pressure_mpa';
      const title = p ? 'Pore pressure' : qty.value === 'vapour_fraction' ? 'Vapour fraction' : 'Liquid fraction';
      clear(bar2, colorBar(title, lo, hi, p ? 'MPa' : '', (v) => num(v, p ? 6 : 3)));
    };
    clear(fluidBox,
      h('div', { class: 'controls' },
        h('label', { for: 'fluid-snap' }, 'Snapshot'), sel,
        h('label', { for: 'fluid-qty' }, 'Colour by'), qty,
        h('label', { class: 'check', for: 'fluid-vectors' }, vec, ' velocity vectors')),
      bar2, fluidView.canvas, info);
    cleanups.push(() => fluidView.destroy());
    async function showFluid(name) {
      try {
        const s = await getSnapshot(name);
        if (!s.fluid) { info.textContent = 'This snapshot holds no pore fluid.'; fluidView.setFluid(null); return; }
        fluidView.setFluid(s.fluid, positionsOf(s), boundsOf(s));
        legend();
        let vmax = 0;
        for (let k = 0; k < s.fluid.n; k++) vmax = Math.max(vmax, Math.hypot(s.fluid.vx?.[k] || 0, s.fluid.vy?.[k] || 0));
        info.textContent = `${int(s.fluid.n)} virtual pores; largest pore fluid speed ${withUnit(vmax, 'm/s')} (the longest arrow).`;
      } catch (e) { info.textContent = `Could not load the snapshot: ${e.message}`; }
    }
    showFluid(sel.value);
  }

  // --- live updates -------------------------------------------------------------------
  function onJobUpdate(data) {
    const before = st.job.status;
    st.job = adapt.job({ ...st.job, ...data, progress: { ...st.job.progress, ...(data.progress || {}) } });
    updateHead();
    const p = st.job.progress;
    if (Number.isFinite(Number(p.strain_percent)) && Number.isFinite(Number(p.stress_mpa)) && !st.curve) {
      const xs = st.livePts.strain;
      if (!xs.length || Number(p.strain_percent) > xs[xs.length - 1]) {
        xs.push(Number(p.strain_percent)); st.livePts.stress.push(Number(p.stress_mpa));
      }
    }
    if (ACTIVE.has(st.job.status)) {
      plotCurve();
    } else if (before !== st.job.status && !st.finishedLoaded) {
      // Finished: the summary and the complete result are there now.
      st.finishedLoaded = true;
      api.job(id).then((j) => { st.job = j; updateHead(); loadResults(); }).catch(() => {});
    }
  }
  cleanups.push(live.subscribe((ev) => { if (ev.type === 'job' && String(ev.id) === String(id) && st.job) onJobUpdate(ev.data); }));
  const poll = setInterval(async () => {
    if (!st.job || !ACTIVE.has(st.job.status)) return;
    try { const j = await api.job(id); onJobUpdate({ ...j, progress: j.progress }); } catch { /* the next event or poll retries */ }
  }, 2000);
  cleanups.push(() => clearInterval(poll));

  start();
  return () => {
    st.alive = false;
    for (const c of cleanups) c();
    for (const p of Object.values(st.plots)) p.destroy();
  };
}

function positionsOf(s) {
  const x = new Float64Array(s.n), y = new Float64Array(s.n);
  for (let i = 0; i < s.n; i++) { x[i] = s.x0[i] + (s.ux ? s.ux[i] : 0); y[i] = s.y0[i] + (s.uy ? s.uy[i] : 0); }
  return { x, y };
}

function boundsOf(s) {
  let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity;
  for (let i = 0; i < s.n; i++) {
    const r = s.radius ? s.radius[i] : 0;
    xmin = Math.min(xmin, s.x0[i] - r); xmax = Math.max(xmax, s.x0[i] + r);
    ymin = Math.min(ymin, s.y0[i] - r); ymax = Math.max(ymax, s.y0[i] + r);
  }
  return { xmin, xmax, ymin, ymax };
}

function paramsTable(params) {
  const rows = Object.entries(params || {});
  if (!rows.length) return note('No parameters recorded.', 'empty');
  return h('table', { class: 'data compact' },
    h('thead', null, h('tr', null, h('th', { scope: 'col' }, 'Field'), h('th', { scope: 'col' }, 'Value'))),
    h('tbody', null, rows.map(([k, v]) => h('tr', null, h('td', null, h('code', null, k)), h('td', { class: 'num' }, typeof v === 'number' ? String(v) : JSON.stringify(v))))));
}

