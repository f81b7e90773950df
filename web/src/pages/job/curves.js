// The job page's curve panels: stress against strain (Fig. 2), broken bonds (Figs. 7, 15)
// and, for wet runs, mean pore pressure (Fig. 16) and pore fluid speed (Fig. 17).
import { h, clear, note, section } from '../../dom.js';
import { linePlot } from '../../plots.js';

// Returns {element, draw(curve, livePts, job), destroy()}. draw plots the finished curve
// (adapt.curve) or, while there is none, the live points {strain, stress} of the progress.
// test: 'tension' or 'compression' (issue 22: a compression run's curve is positive in compression).
export function curvePanels(wet, test = 'tension') {
  const stressSec = section(test === 'compression' ? 'Stress against strain (compression positive)' : 'Stress against strain', 'Fig. 2');
  const brokenSec = section('Broken bonds against strain', 'Figs. 7, 15');
  const curveNote = h('div'), brokenNote = h('div');
  stressSec.append(curveNote); brokenSec.append(brokenNote);
  const plots = {};
  plots.stress = linePlot(stressSec, {
    label: 'Vertical normal stress σ_y [MPa] against vertical normal strain ε_y [%]',
    xLabel: 'ε_y [%]', yLabel: 'σ_y [MPa]', series: [{ label: 'σ_y [MPa]', color: '#1f4e9c' }],
  }, [[], []]);
  plots.broken = linePlot(brokenSec, {
    label: 'Relative number N of broken bonds [%] against strain ε_y [%]',
    xLabel: 'ε_y [%]', yLabel: 'N [%]',
    series: [{ label: 'all [%]', color: '#c0392b' }, { label: 'tension [%]', color: '#e67e22', dash: [6, 4] }, { label: 'shear [%]', color: '#8e44ad', dash: [2, 3] }],
  }, [[], [], [], []]);
  const rows = [h('div', { class: 'grid2' }, stressSec, brokenSec)];
  if (wet) {
    const pSec = section('Mean pore pressure against strain', 'Fig. 16');
    const vSec = section('Mean pore fluid speed against strain', 'Fig. 17');
    plots.pressure = linePlot(pSec, {
      label: 'Volume-weighted mean pore pressure [MPa] against strain [%]', xLabel: 'ε_y [%]', yLabel: 'p [MPa]',
      series: [{ label: 'mean p [MPa]', color: '#16a085' }],
    }, [[], []]);
    plots.speed = linePlot(vSec, {
      label: 'Mean and largest pore fluid speed [m/s] against strain [%]', xLabel: 'ε_y [%]', yLabel: 'mean v [m/s]', y2Label: 'max v [m/s]',
      series: [{ label: 'mean v [m/s]', color: '#2c3e50' }, { label: 'max v [m/s]', color: '#d35400', dash: [5, 3], scale: 'y2' }],
    }, [[], [], []]);
    rows.push(h('div', { class: 'grid2' }, pSec, vSec));
  }

  function draw(c, livePts, job, active) {
    const x = c ? c.strain_percent : livePts.strain, y = c ? c.stress_mpa : livePts.stress;
    plots.stress.setData([x.slice(), y.slice()]);
    clear(curveNote, x.length ? null : note(active ? 'Waiting for the first points of the curve…' : 'This job has no curve.', 'empty'));
    if (!c) return;
    const bonds = Number(job.summary?.bonds);
    const known = bonds > 0;
    const pct = (arr) => arr.map((v) => (known ? (100 * v) / bonds : v));
    plots.broken.setData([c.strain_percent, pct(c.broken), pct(c.broken_tension), pct(c.broken_shear)]);
    clear(brokenNote, known ? null : note('Bond count not known: the plot shows numbers of broken bonds, not percent.', 'info'));
    if (plots.pressure) {
      plots.pressure.setData([c.strain_percent, c.mean_pressure_mpa]);
      plots.speed.setData([c.strain_percent, c.mean_fluid_speed_m_s, c.max_fluid_speed_m_s]);
    }
  }

  return {
    element: rows, draw, showError: (node) => clear(curveNote, node),
    destroy: () => { for (const p of Object.values(plots)) p.destroy(); },
  };
}
