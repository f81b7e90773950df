// Job page: the header (job/head.js), then for a tension run the paper's figures: the
// curves (job/curves.js), the crack viewer (job/crack.js), the force network at the peak
// (job/forces.js) and, for wet runs, the pore fluid (job/fluid.js). This file loads the job,
// follows its live progress and loads the results once it has succeeded.
import { api } from '../api.js';
import * as adapt from '../adapt.js';
import { h, clear, note, section } from '../dom.js';
import * as live from '../live.js';
import { jobHead, ACTIVE, isWet, testOf } from './job/head.js';
import { curvePanels } from './job/curves.js';
import { snapshotStore } from './job/snapshots.js';
import { crackPanel } from './job/crack.js';
import { forcePanel } from './job/forces.js';
import { fluidPanel } from './job/fluid.js';

export function jobPage(root, id) {
  const st = { job: null, curve: null, livePts: { strain: [], stress: [] }, alive: true, resultsLoaded: false };
  const head = h('div', { class: 'job-head' });
  const body = h('div', { class: 'job-body' });
  clear(root, h('h1', { tabindex: '-1' }, `Job #${id}`), head, body);
  const cleanups = [];
  const fail = (where, e) => note(`${where}: ${e.message}`, 'error');
  const store = snapshotStore(id);
  let header, curves = null, boxes = {};

  async function start() {
    try {
      st.job = await api.job(id);
    } catch (e) {
      clear(head, e.status === 404 ? note(`There is no job #${id}.`, 'error') : fail('Could not load the job', e));
      return;
    }
    if (!st.alive) return;
    header = jobHead(head, st.job, cancel, purge);
    buildBody();
    loadResults();
  }

  async function cancel() {
    try { await api.cancelJob(id); st.job = await api.job(id); header.update(st.job); } catch (e) { header.showError(fail('Cancel failed', e)); }
  }

  async function purge() {
    try {
      st.job = await api.purgeJob(id);
      header.update(st.job);
      for (const box of Object.values(boxes)) if (box) clear(box, note('The result files were purged.', 'empty'));
    } catch (e) { header.showError(fail('Purge failed', e)); }
  }

  function buildBody() {
    if (st.job.kind !== 'tension') {
      clear(body, note(`A ${st.job.kind} job reports its figures in the summary above; it records no curve or snapshots.`, 'empty'));
      return;
    }
    const wet = isWet(st.job);
    curves = curvePanels(wet, testOf(st.job));
    cleanups.push(curves.destroy);
    boxes = {
      crack: h('div', null, note('The crack viewer shows the snapshots once the run has finished.', 'empty')),
      force: h('div', null, note('The force network is recorded at the peak; it appears once the run has finished.', 'empty')),
      fluid: wet ? h('div', null, note('The pore-fluid view shows the snapshots once the run has finished.', 'empty')) : null,
    };
    clear(body, curves.element,
      section('Crack viewer', 'Figs. 3-6, 11-14', boxes.crack),
      section('Force network at the peak', 'Fig. 8', boxes.force),
      wet ? section('Pore fluid', 'Fig. 18', boxes.fluid) : null);
  }

  const drawCurves = () => curves?.draw(st.curve, st.livePts, st.job, ACTIVE.has(st.job.status));

  // Results are served once a job has succeeded (its result file is complete); until then
  // the progress reports draw the curve.
  async function loadResults() {
    if (!curves) return;
    drawCurves();
    if (st.job.purged) {
      for (const box of Object.values(boxes)) if (box) clear(box, note('No results: the result files were purged.', 'empty'));
      return;
    }
    if (st.job.status !== 'succeeded') {
      if (!ACTIVE.has(st.job.status)) {
        for (const box of Object.values(boxes)) if (box) clear(box, note(`No results: the job ${st.job.status}.`, 'empty'));
      }
      return;
    }
    st.resultsLoaded = true;
    await Promise.all([loadCurve(), loadSnapshots()]);
    if (st.alive) loadForceNetwork();
  }

  async function loadCurve() {
    try { st.curve = await api.curve(id); } catch (e) { curves.showError(fail('Could not load the curve', e)); }
    if (st.alive) drawCurves();
  }

  async function loadSnapshots() {
    try { await store.load(); } catch (e) {
      clear(boxes.crack, fail('Could not load the snapshots', e));
      return;
    }
    if (!st.alive) return;
    if (!store.list.length) { clear(boxes.crack, note('This job recorded no snapshots.', 'empty')); return; }
    let fluid = null;
    // The fluid view waits for the first snapshot drawn, so both do not fetch at once.
    const crack = crackPanel(boxes.crack, store, id, () => {
      if (boxes.fluid && !fluid && st.alive) { fluid = fluidPanel(boxes.fluid, store); cleanups.push(fluid.destroy); }
    });
    cleanups.push(crack.destroy);
  }

  async function loadForceNetwork() {
    try {
      const net = await api.forceNetwork(id);
      if (!st.alive) return;
      cleanups.push((await forcePanel(boxes.force, net, store)).destroy);
    } catch (e) {
      clear(boxes.force, e.status === 404 ? note('This run recorded no force network.', 'empty') : fail('Could not load the force network', e));
    }
  }

  // A status or progress event, or a poll: the job's new state, and its point on the live curve.
  function onJobUpdate(data) {
    const before = st.job.status;
    st.job = adapt.job({ ...st.job, ...data, progress: { ...st.job.progress, ...(data.progress || {}) } });
    header.update(st.job);
    const p = st.job.progress, xs = st.livePts.strain;
    if (Number.isFinite(p.strain_percent) && Number.isFinite(p.stress_mpa) && (!xs.length || p.strain_percent > xs[xs.length - 1])) {
      xs.push(p.strain_percent); st.livePts.stress.push(p.stress_mpa);
    }
    if (ACTIVE.has(st.job.status)) {
      drawCurves();
    } else if (before !== st.job.status && !st.resultsLoaded) {
      // Finished: the summary and the complete result are there now.
      st.resultsLoaded = true;
      api.job(id).then((j) => { st.job = j; header.update(j); loadResults(); }).catch(() => {});
    }
  }
  cleanups.push(live.subscribe((ev) => { if (ev.type === 'job' && String(ev.id) === String(id) && st.job) onJobUpdate(ev.data); }));
  const poll = setInterval(async () => {
    if (!st.job || !ACTIVE.has(st.job.status)) return;
    try { onJobUpdate(await api.job(id)); } catch { /* the next event or poll retries */ }
  }, 2000);
  cleanups.push(() => clearInterval(poll));

  start();
  return () => {
    st.alive = false;
    for (const c of cleanups) c();
  };
}
