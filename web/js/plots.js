// The job page's plots, drawn with plotly.js (loaded as a classic script: window.Plotly).
import { deg, num, parameterLabel } from './format.js';

const FONT = { family: 'system-ui, "DejaVu Sans", sans-serif', size: 12, color: '#1d2733' };
const CONFIG = { displaylogo: false, responsive: true, modeBarButtonsToRemove: ['select2d', 'lasso2d'] };
const COLORSCALE = 'Viridis';
const BAND_FILL = 'rgba(30, 123, 79, 0.13)';
const TARGET_LINE = '#1e7b4f';
const TARGET_CONTOUR = '#e4572e';

/** Whether plotly.js is there (it is installed by scripts/setup into web/node_modules). */
export function havePlotly() {
  return typeof window.Plotly !== 'undefined';
}

/** Whether this browser can draw WebGL, which the 3D surface needs. */
export function haveWebGl() {
  try {
    const canvas = document.createElement('canvas');
    return Boolean(canvas.getContext('webgl2') || canvas.getContext('webgl'));
  } catch {
    return false;
  }
}

/** Replaces a plot's contents by a message. */
export function plotMessage(node, text) {
  if (havePlotly()) window.Plotly.purge(node);
  node.replaceChildren(Object.assign(document.createElement('div'), { className: 'plot-message', textContent: text }));
}

const axisTitle = (factor) => `${factor.letter}: ${parameterLabel(factor.parameter)}`;

/**
 * Angle of every run (design and verification) with the lab band target ± tolerance; runs without a heap
 * are marked "no heap" at the foot of the plot.
 */
export function drawAngles(node, runs, target) {
  const label = (r) => `${r.stage === 'verification' ? 'V' : r.stage === 'design' ? 'D' : 'R'}${r.index + 1}`;
  const traces = [];
  const stages = [
    ['design', 'design run', { color: '#1f5f99', symbol: 'circle', size: 9 }],
    ['verification', 'verification run', { color: '#d9730d', symbol: 'diamond', size: 11 }],
    ['single', 'run', { color: '#1f5f99', symbol: 'circle', size: 9 }],
  ];
  for (const [stage, name, marker] of stages) {
    const measured = runs.filter((r) => r.stage === stage && r.angle_of_repose_deg !== null);
    if (!measured.length) continue;
    traces.push({
      type: 'scatter', mode: 'markers', name, marker: { ...marker, line: { color: '#fff', width: 1 } },
      x: measured.map(label), y: measured.map((r) => r.angle_of_repose_deg),
      text: measured.map((r) => `run ${r.id}: A ${num(r.parameters.restitution, 3)}, μs ${num(r.parameters.static_friction, 3)}, μr ${num(r.parameters.rolling_friction, 3)}`),
      hovertemplate: '%{x}: %{y:.2f}°<br>%{text}<extra></extra>',
    });
  }
  const categories = runs.map(label);
  const annotations = runs
    .filter((r) => r.angle_of_repose_deg === null)
    .map((r) => ({
      x: label(r), y: 0.02, xref: 'x', yref: 'paper', yanchor: 'bottom', showarrow: false, textangle: -90,
      text: r.state === 'succeeded' ? 'no heap' : r.state, font: { size: 11, color: '#9a6700' },
    }));
  const shapes = [];
  if (target) {
    const low = target.mean_deg - target.tolerance_deg;
    const high = target.mean_deg + target.tolerance_deg;
    shapes.push({ type: 'rect', xref: 'paper', x0: 0, x1: 1, y0: low, y1: high, fillcolor: BAND_FILL, line: { width: 0 }, layer: 'below' });
    shapes.push({ type: 'line', xref: 'paper', x0: 0, x1: 1, y0: target.mean_deg, y1: target.mean_deg, line: { color: TARGET_LINE, width: 1.5, dash: 'dash' } });
    annotations.push({
      xref: 'paper', x: 1, y: high, yanchor: 'bottom', xanchor: 'right', showarrow: false,
      text: `lab ${num(target.mean_deg)} ± ${num(target.tolerance_deg)}°`, font: { size: 11, color: TARGET_LINE },
    });
  }
  const angles = runs.map((r) => r.angle_of_repose_deg).filter((a) => a !== null);
  const values = target ? [...angles, target.mean_deg - target.tolerance_deg, target.mean_deg + target.tolerance_deg] : angles;
  const range = values.length ? [Math.floor(Math.min(...values) - 3), Math.ceil(Math.max(...values) + 3)] : [0, 50];
  window.Plotly.react(node, traces, {
    font: FONT, margin: { l: 60, r: 20, t: 10, b: 45 }, height: 340, showlegend: true,
    legend: { orientation: 'h', x: 0, y: 1.08 },
    xaxis: { title: { text: 'run' }, type: 'category', categoryorder: 'array', categoryarray: categories },
    yaxis: { title: { text: 'angle of repose (°)' }, range, zeroline: false },
    shapes, annotations, plot_bgcolor: '#fff', paper_bgcolor: '#fff',
  }, CONFIG);
}

/** The 3D response surface of one grid (Fig. 8a), with the optimum marked when it lies on the slice. */
export function drawSurface(node, grid, factors, z, marks) {
  const [fx, fy] = [factors[grid.x], factors[grid.y]];
  const traces = [{
    type: 'surface', x: grid.x_values, y: grid.y_values, z, colorscale: COLORSCALE, name: 'fit',
    colorbar: { title: { text: 'angle (°)' }, thickness: 14, len: 0.8 },
    contours: { z: { show: true, usecolormap: true, project: { z: true } } },
    hovertemplate: `${grid.x} %{x:.3f}<br>${grid.y} %{y:.3f}<br>%{z:.2f}°<extra></extra>`,
  }];
  if (marks.best) {
    traces.push({
      type: 'scatter3d', mode: 'markers', name: 'optimum', x: [marks.best.x], y: [marks.best.y], z: [marks.best.z],
      marker: { size: 6, color: '#d62728', symbol: 'diamond', line: { color: '#fff', width: 1 } },
      hovertemplate: `optimum<br>${grid.x} %{x:.3f}, ${grid.y} %{y:.3f}<br>%{z:.2f}°<extra></extra>`,
    });
  }
  window.Plotly.react(node, traces, {
    font: FONT, margin: { l: 0, r: 0, t: 30, b: 0 }, height: 460, showlegend: false,
    title: { text: `angle of repose over ${grid.x} and ${grid.y}`, font: { size: 13 } },
    scene: {
      xaxis: { title: { text: axisTitle(fx) } }, yaxis: { title: { text: axisTitle(fy) } }, zaxis: { title: { text: 'angle (°)' } },
      camera: { eye: { x: 1.6, y: -1.6, z: 0.9 } }, aspectmode: 'cube',
    },
  }, CONFIG);
}

/**
 * Labelled contours of one grid (Fig. 8b, c) with the target contour and band, the optimum (star) and
 * the solution set (its settings' values on these two factors).
 */
export function drawContour(node, grid, factors, z, marks, target) {
  const [fx, fy] = [factors[grid.x], factors[grid.y]];
  const traces = [{
    type: 'contour', x: grid.x_values, y: grid.y_values, z, colorscale: COLORSCALE, name: 'fit', ncontours: 14,
    contours: { showlabels: true, labelfont: { size: 11, color: '#fff' } }, line: { width: 0.6, color: 'rgba(255,255,255,0.6)' },
    colorbar: { title: { text: 'angle (°)' }, thickness: 14 },
    hovertemplate: `${grid.x} %{x:.3f}<br>${grid.y} %{y:.3f}<br>%{z:.2f}°<extra></extra>`,
  }];
  if (target) {
    const line = (value, dash, width, name) => ({
      type: 'contour', x: grid.x_values, y: grid.y_values, z, showscale: false, hoverinfo: 'skip', name, showlegend: true,
      contours: { coloring: 'none', start: value, end: value, size: 1, showlabels: false }, line: { color: TARGET_CONTOUR, width, dash },
    });
    traces.push(line(target.mean_deg, 'solid', 2.5, `target ${num(target.mean_deg)}°`));
    traces.push(line(target.mean_deg - target.tolerance_deg, 'dot', 1.5, `band ± ${num(target.tolerance_deg)}°`));
    traces.push({ ...line(target.mean_deg + target.tolerance_deg, 'dot', 1.5, 'band'), showlegend: false });
  }
  if (marks.solutions.length) {
    traces.push({
      type: 'scatter', mode: 'markers', name: 'solution set', x: marks.solutions.map((s) => s.x), y: marks.solutions.map((s) => s.y),
      text: marks.solutions.map((s) => s.text),
      marker: { size: 7, color: '#ffffff', line: { color: '#17212d', width: 1.2 } }, cliponaxis: false,
      hovertemplate: 'solution<br>%{text}<extra></extra>',
    });
  }
  if (marks.best) {
    traces.push({
      type: 'scatter', mode: 'markers', name: 'optimum', x: [marks.best.x], y: [marks.best.y], text: [marks.best.text],
      marker: { size: 16, color: '#d62728', symbol: 'star', line: { color: '#fff', width: 1.2 } }, cliponaxis: false,
      hovertemplate: 'optimum<br>%{text}<extra></extra>',
    });
  }
  window.Plotly.react(node, traces, {
    font: FONT, margin: { l: 60, r: 10, t: 30, b: 50 }, height: 460,
    title: { text: `contours of the angle (°) over ${grid.x} and ${grid.y}`, font: { size: 13 } },
    legend: { orientation: 'h', x: 0, y: -0.18 },
    xaxis: { title: { text: axisTitle(fx) }, range: [fx.low, fx.high], constrain: 'domain' },
    yaxis: { title: { text: axisTitle(fy) }, range: [fy.low, fy.high] },
  }, CONFIG);
}

/** Text for a setting's hover: "A 0.72, B 0.56, C 0.27 → 39.78°". */
export function settingText(setting) {
  const parts = Object.entries(setting.actual).map(([letter, value]) => `${letter} ${num(value, 3)}`);
  return `${parts.join(', ')} → ${deg(setting.predicted_deg)}`;
}

/**
 * A lateral test's curve: the bed's resistance against the sleeper's displacement (mm), its split by the
 * sleeper's faces (base, cribs, shoulder) dashed, the readings as markers, and measured rounds (result.json's
 * `measured.rounds`, in m and N) as grey lines with their points.
 */
export function drawLateral(node, curve, readings, rounds = []) {
  const mm = curve.displacement.map((d) => d * 1000);
  const line = (name, values, style) => ({
    type: 'scatter', mode: 'lines', name, x: mm, y: values, line: style,
    hovertemplate: `${name} %{y:.1f} N at %{x:.2f} mm<extra></extra>`,
  });
  const traces = [
    line('total', curve.lateral_force, { color: '#1f5f99', width: 2.5 }),
    line('base', curve.base, { color: '#d9730d', width: 1.4, dash: 'dash' }),
    line('cribs', curve.cribs, { color: '#1e7b4f', width: 1.4, dash: 'dash' }),
    line('shoulder', curve.shoulder, { color: '#8e44ad', width: 1.4, dash: 'dash' }),
  ];
  const greys = ['#555', '#888', '#aaa', '#333'];
  rounds.forEach((round, i) => traces.push({
    type: 'scatter', mode: 'lines+markers', name: `measured round ${round.test}`, x: round.displacement.map((d) => d * 1000),
    y: round.force, line: { color: greys[i % greys.length], width: 1.6, dash: 'dot' }, marker: { size: 6, color: greys[i % greys.length] },
    hovertemplate: `round ${round.test}: %{y:.1f} N at %{x:.2f} mm<extra></extra>`,
  }));
  if (readings?.length) {
    traces.push({
      type: 'scatter', mode: 'markers', name: 'readings', x: readings.map((r) => r.displacement * 1000),
      y: readings.map((r) => r.force), marker: { size: 10, color: '#e4572e', symbol: 'diamond', line: { color: '#fff', width: 1 } },
      hovertemplate: 'at %{x:.1f} mm: %{y:.1f} N<extra></extra>',
    });
  }
  window.Plotly.react(node, traces, {
    font: FONT, margin: { l: 60, r: 20, t: 20, b: 50 }, height: 380, legend: { orientation: 'h', y: -0.2 },
    xaxis: { title: { text: 'lateral displacement of the sleeper (mm)' }, zeroline: false },
    yaxis: { title: { text: 'lateral resistance (N)' }, rangemode: 'tozero' },
  }, CONFIG);
}
