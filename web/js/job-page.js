// One job: its runs and their angles against the lab band, the fitted equation, the ANOVA (Tables 4 and 5),
// the response surface and its contours (Fig. 8), the verification with its t test, and the heap pictures.
// Polls while the job runs.
import { ApiError, FINAL_STATES, fetchWithToken, getJson, postJson, snapshotUrl } from './api.js';
import { deg, duration, el, num, parameterLabel, progressBar, pValue, stateBadge, term, when } from './format.js';
import { drawAngles, drawContour, drawLateral, drawSurface, havePlotly, haveWebGl, plotMessage, settingText } from './plots.js';
import { gridValues, verifiedPredictor } from './surface-model.js';

const POLL_MS = 2000;
const PARAMETERS = ['restitution', 'static_friction', 'rolling_friction'];
const $ = (selector) => document.querySelector(selector);
const jobId = Number(new URLSearchParams(location.search).get('id'));

const state = { job: null, runs: [], surface: null, model: null, heapRun: null, heapKey: '', lateralRun: null };

// ---- header and summary ---------------------------------------------------------------------------------

/** The lab target: the verification report's (it says what the test used), else the request's, else the fit's. */
function target() {
  const optimum = state.surface?.optimum;
  const candidates = [verificationReport()?.target, state.job?.request?.target,
    optimum && { mean_deg: optimum.target_deg, tolerance_deg: optimum.tolerance_deg }];
  const t = candidates.find((c) => c && typeof c.mean_deg === 'number');
  return t ? { mean_deg: t.mean_deg, tolerance_deg: t.tolerance_deg ?? 0 } : null;
}

/** The verification report: result.verification of a calibration or of a verification job. */
function verificationReport() {
  return state.job?.result?.verification ?? null;
}

function renderHeader() {
  const { job } = state;
  document.title = `#${job.id} ${job.name} · ballast`;
  $('#job-title').textContent = `#${job.id} ${job.name}`;
  const stage = (job.kind === 'calibration' || job.kind === 'loop') && job.state === 'running' ? ` · ${job.stage} stage` : '';
  $('#job-subtitle').replaceChildren(
    `${job.kind}${stage} · `, stateBadge(job.state),
    ` · submitted ${when(job.created_at)}`, job.finished_at ? ` · finished ${when(job.finished_at)}` : '',
    ` · engine ${job.engine_version}`,
  );
  $('#job-progress').replaceChildren(progressBar(job.progress));
  $('#cancel').hidden = FINAL_STATES.has(job.state);
  const error = $('#job-error');
  error.hidden = !job.error;
  error.textContent = job.error ? `The job failed: ${job.error}` : '';
}

function figure(label, value, detail, attributes = {}) {
  return el('div', { class: 'figure', ...attributes }, el('div', { class: 'label' }, label), el('div', { class: 'value' }, value),
    detail ? el('div', { class: 'detail' }, detail) : null);
}

function renderSummary() {
  const { job } = state;
  const figures = [];
  const t = target();
  if (t) figures.push(figure('Lab target', `${num(t.mean_deg)} ± ${num(t.tolerance_deg)}°`, job.request?.target?.source === 'lab' ? 'from the lab tests' : 'mean ± tolerance'));
  const optimum = job.kind === 'calibration' ? job.result?.optimum ?? state.surface?.optimum?.best : null;
  if (optimum) {
    for (const p of PARAMETERS) if (optimum.parameters?.[p] !== undefined) figures.push(figure(parameterLabel(p), num(optimum.parameters[p], 3), 'at the optimum'));
    figures.push(figure('Predicted angle', deg(optimum.predicted_deg), optimum.in_band ? 'in the band' : `${num(optimum.miss_deg)}° from the target`,
      { 'data-figure': 'predicted' }));
  }
  if (job.kind === 'verification' && job.request?.parameters) {
    for (const p of PARAMETERS) figures.push(figure(parameterLabel(p), num(job.request.parameters[p], 3), 'verified'));
  }
  const report = verificationReport();
  if (report) {
    figures.push(figure('Verification', deg(report.mean_deg), `mean of ${report.n} runs, sd ${num(report.sd_deg)}°`));
    if (report.t_test) figures.push(figure('t test', `p = ${pValue(report.t_test.p)}`, report.t_test.p >= (report.equivalence?.alpha ?? 0.05) ? 'no significant difference' : 'significantly different'));
  }
  if (job.kind === 'repose' && job.result) figures.push(figure('Angle of repose', deg(job.result.angle_of_repose_deg), job.result.heap === false ? 'no heap' : null));
  if (job.kind === 'lateral' && job.result) {
    const at2 = job.result.resistance.find((r) => r.displacement === 0.002);
    if (at2) figures.push(figure('Resistance at 2 mm', `${num(at2.force, 1)} N`, `line over ${num(at2.window[0] * 1000, 1)}–${num(at2.window[1] * 1000, 1)} mm`, { 'data-figure': 'resistance-2mm' }));
    figures.push(figure('Plateau', `${num(job.result.plateau, 1)} N`, `mean from ${num(job.result.plateau_from ?? 0, 1)} mm`));
  }
  $('#figures').replaceChildren(...figures);
  const status = job.result?.optimum_status ?? state.surface?.optimum?.status;
  const reached = state.surface?.optimum?.target_reached ?? true;
  $('#optimum-status').replaceChildren(status ? el('div', { class: `callout ${reached ? '' : 'warn'}` }, `Optimum: ${status}.`) : '');
  $('#summary').hidden = figures.length === 0;
}

// ---- runs -----------------------------------------------------------------------------------------------

/** Factor letters by parameter name (calibration), for the column heads. */
function letters() {
  const factors = state.job?.request?.factors ?? [];
  return Object.fromEntries(factors.map((f) => [f.parameter, f.letter]));
}

function runLabel(run) {
  return `${run.stage === 'verification' ? 'V' : run.stage === 'design' ? 'D' : 'R'}${run.index + 1}`;
}

/** Where a run sent to Slurm is: its array task, Slurm's state and the node (or why it waits). */
function slurmPlacement(slurm) {
  if (!slurm) return '';
  const where = slurm.node ? ` on ${slurm.node}` : slurm.reason ? ` (${slurm.reason})` : '';
  return el('span', { class: 'muted', title: 'Slurm array task (squeue -j, scontrol show job)' }, ` · Slurm ${slurm.task} ${slurm.state.toLowerCase()}${where}`);
}

function runState(run) {
  const running = state.job?.progress?.running?.find((r) => r.run_id === run.id);
  if (running) {
    const progress = running.phase === 'pending' ? ' waiting' : ` ${running.phase} ${num(running.simulated_time, 1)} s · ${Math.round(running.fraction * 100)}%`;
    return el('span', {}, stateBadge('running'), el('span', { class: 'muted' }, progress), slurmPlacement(running.slurm));
  }
  const retried = run.task_failures > 0 ? el('span', { class: 'muted', title: 'Slurm tasks that ended without its result' }, ` · ${run.task_failures} task failure(s)`) : '';
  return el('span', {}, stateBadge(run.state), retried);
}

function inBand(angle) {
  const t = target();
  if (!t || angle === null) return '';
  return Math.abs(angle - t.mean_deg) <= t.tolerance_deg ? el('span', { class: 'badge yes', title: 'within the lab band' }, 'in band') : '';
}

function renderRuns() {
  const byLetter = letters();
  const head = el('tr', {}, el('th', {}, 'Run'),
    PARAMETERS.map((p) => el('th', { class: 'num' }, byLetter[p] ? `${byLetter[p]}: ${parameterLabel(p)}` : parameterLabel(p))),
    el('th', { class: 'num' }, 'Seed'), el('th', {}, 'State'), el('th', { class: 'num' }, 'Angle'), el('th', { class: 'num' }, 'Slope fit'),
    el('th', {}, ''), el('th', { class: 'num' }, 'Wall time'));
  $('#runs thead').replaceChildren(head);
  const rows = [];
  let stage = null;
  // Stages in the order a job makes them (the API sorts them by name).
  const order = ['single', 'design', 'verification', 'predictions', 'sensitivities', 'effect'];
  const runs = [...state.runs].sort((a, b) => order.indexOf(a.stage) - order.indexOf(b.stage) || a.index - b.index);
  for (const run of runs) {
    if (run.stage !== stage) {
      stage = run.stage;
      const count = state.runs.filter((r) => r.stage === stage).length;
      rows.push(el('tr', { class: 'group' }, el('td', { colspan: 10 }, `${stage === 'single' ? 'Run' : `${stage[0].toUpperCase()}${stage.slice(1)} runs`} (${count})`)));
    }
    const noHeap = run.state === 'succeeded' && !run.heap;
    rows.push(el('tr', {
      class: `clickable${noHeap ? ' no-heap' : ''}${state.heapRun === run.id ? ' selected' : ''}`, 'data-run-id': run.id, 'data-stage': run.stage,
      onclick: () => selectHeapRun(run.id, true),
    },
    el('td', {}, el('strong', {}, runLabel(run)), el('span', { class: 'muted' }, ` #${run.id}`)),
    PARAMETERS.map((p) => el('td', { class: 'num' }, num(run.parameters[p], 3))),
    el('td', { class: 'num' }, run.seed),
    el('td', {}, runState(run), run.error ? el('div', { class: 'error-text' }, run.error) : null),
    el('td', { class: 'num angle', title: noHeap && run.heap_reason ? run.heap_reason : null },
      noHeap ? 'no heap' : deg(run.angle_of_repose_deg)),
    el('td', { class: 'num' }, deg(run.slope_fit_angle_deg)),
    el('td', {}, inBand(run.angle_of_repose_deg)),
    el('td', { class: 'num' }, duration(run.wall_time))));
  }
  $('#runs tbody').replaceChildren(...(rows.length ? rows : [el('tr', {}, el('td', { class: 'muted' }, 'No runs yet.'))]));
}

function renderAngles() {
  const node = $('#angles-plot');
  // A loop's runs are conditions and candidates, not tries at one target: its card shows them instead; a
  // lateral test measures no angle.
  const noAngles = state.job?.kind === 'loop' || state.job?.kind === 'lateral';
  $('#angles-card').hidden = noAngles;
  if (noAngles) return;
  if (!havePlotly()) return plotMessage(node, 'plotly.js is missing: run scripts/setup (it installs web/node_modules).');
  if (!state.runs.length) return plotMessage(node, 'No runs yet.');
  drawAngles(node, state.runs, target());
}

// ---- fit: equation, Table 4, Table 5 ---------------------------------------------------------------------

function coefficient(value) {
  const magnitude = Math.abs(value);
  return magnitude >= 0.01 || magnitude === 0 ? num(magnitude, 2) : magnitude.toPrecision(3);
}

function renderEquation() {
  const { surface } = state;
  const coding = document.querySelector('input[name="coding"]:checked').value;
  const parts = [];
  surface.terms.forEach((t, i) => {
    const b = surface.coefficients[coding][t].estimate;
    const sign = b < 0 ? '−' : '+';
    const body = `${coefficient(b)}${t === '1' ? '' : term(t)}`;
    parts.push(i === 0 ? `${b < 0 ? '−' : ''}${body}` : ` ${sign} ${body}`);
  });
  const legend = surface.factors.map((f) => `${f.letter} = ${parameterLabel(f.parameter)}${coding === 'coded' ? ` (−1 at ${f.low}, +1 at ${f.high})` : ''}`).join(', ');
  $('#equation').replaceChildren(el('span', {}, `θ = ${parts.join('')}`), el('span', { class: 'legend' }, `θ: angle of repose (°); ${legend}.`));
}

function anovaRow(name, row, { cls = '', ms = true, f = true } = {}) {
  if (!row) return null;
  return el('tr', { class: cls, 'data-source': name },
    el('td', {}, name), el('td', { class: 'num' }, num(row.ss)), el('td', { class: 'num' }, row.df ?? '–'),
    el('td', { class: 'num' }, ms ? num(row.ms) : '–'), el('td', { class: 'num' }, f ? num(row.f) : '–'),
    el('td', { class: 'num' }, f ? pValue(row.p) : '–'));
}

function renderAnova() {
  const { anova } = state.surface;
  const rows = [anovaRow('Model', anova.model, { cls: 'model' })];
  for (const t of state.surface.terms) if (anova.terms[t]) rows.push(anovaRow(term(t), anova.terms[t], { cls: 'sub' }));
  rows.push(anovaRow('Residual error', anova.residual, { f: false }));
  rows.push(anovaRow('Lack of fit', anova.lack_of_fit, { cls: 'sub' }));
  rows.push(anovaRow('Pure error', anova.pure_error, { cls: 'sub', f: false }));
  rows.push(anovaRow('Total', anova.total, { cls: 'total', ms: false, f: false }));
  if (!anova.lack_of_fit) rows.splice(rows.length - 2, 0, el('tr', { class: 'sub', 'data-source': 'Lack of fit' }, el('td', {}, 'Lack of fit'), el('td', { colspan: 5, class: 'muted' }, 'no degrees of freedom')));
  $('#anova').replaceChildren(
    el('thead', {}, el('tr', {}, ['Variance source', 'Sum of squares', 'df', 'Mean square', 'F-value', 'p-value'].map((h, i) => el('th', { class: i ? 'num' : '' }, h)))),
    el('tbody', {}, rows));
  $('#anova-note').textContent = `${anova.sums_of_squares} sums of squares, ${anova.coding} units; terms kept by ${state.surface.selection.method} selection${state.surface.selection.alpha ? ` at p < ${state.surface.selection.alpha}` : ''}.`;
  const check = state.surface.selection.lack_of_fit_check;  // absent from surfaces fitted before it existed
  $('#lack-of-fit-note').hidden = !check;
  $('#lack-of-fit-note').textContent = check ? lackOfFitText(check) : '';
}

/** What the service did about lack of fit: nothing to do, or the widened fit and the error before and after. */
function lackOfFitText(check) {
  if (check.p === null) return `Lack of fit not tested: ${check.reason}.`;
  if (!check.triggered) return `Lack of fit p = ${pValue(check.p)}: none at p < ${check.level}.`;
  const w = check.widened;
  if (!w) return `Lack of fit p = ${pValue(check.p)}: ${check.reason}.`;
  const added = w.added.map((t) => term(t.term) + (t.aliases.length ? ` (on this design ${t.aliases.join('; ')})` : ''));
  const changes = [added.length ? `adding ${added.join(', ')}` : 'adding no term',
    ...(w.removed.length ? [`dropping ${w.removed.map(term).join(', ')}`] : [])].join(', ');
  const after = w.saturated ? 'the widened model has a term for every distinct setting, so it cannot be tested'
    : `lack of fit p = ${pValue(w.lack_of_fit_p)} after`;
  const b = w.error_before, a = w.error_after;
  return `Lack of fit p = ${pValue(check.p)} < ${check.level}: selected again from the ${w.candidates} candidates, ${changes}; ${after}. ` +
    `Error before → after: residual sd ${deg(b.sd)} → ${deg(a.sd)}, leave-one-out RMSE ${deg(b.loo_rmse)} → ${deg(a.loo_rmse)}. ${w.note[0].toUpperCase()}${w.note.slice(1)}.`;
}

function renderStatistics() {
  const s = state.surface.statistics;
  const rows = [
    ['Standard deviation', num(s.sd)], ['Mean', num(s.mean)], ['Coefficient of variation (%)', num(s.cv_pct)],
    ['R²', num(s.r2)], ['Adjusted R²', num(s.adj_r2)], ['Predicted R²', num(s.pred_r2)], ['Precision (adequate)', num(s.adequate_precision)],
    ['Runs fitted', s.runs], ['Seed-to-seed sd (replicates)', s.replicates?.pooled_sd_deg === undefined ? '–' : `${num(s.replicates.pooled_sd_deg)}°`],
  ];
  $('#statistics').replaceChildren(
    el('thead', {}, el('tr', {}, el('th', {}, 'Statistical parameter'), el('th', { class: 'num' }, 'Value'))),
    el('tbody', {}, rows.map(([k, v]) => el('tr', {}, el('td', {}, k), el('td', { class: 'num' }, v)))));
  const warnings = state.surface.warnings ?? [];
  $('#warnings-box').hidden = warnings.length === 0;
  $('#warnings-summary').textContent = `${warnings.length} note${warnings.length === 1 ? '' : 's'} on the fit`;
  $('#warnings').replaceChildren(...warnings.map((w) => el('li', {}, w)));
  const selection = state.surface.selection;
  const dropped = (selection.steps ?? []).map((s) => s.removed ?? s.term ?? '').filter(Boolean);
  const notes = [];
  if (dropped.length) notes.push(`dropped by backward elimination: ${dropped.map(term).join(', ')}`);
  if (selection.not_estimable?.length) notes.push(`not estimable on this design: ${selection.not_estimable.map((n) => `${term(n.term)} (${n.reason})`).join('; ')}`);
  $('#selection-note').textContent = notes.length ? `Terms ${notes.join('; ')}.` : '';
}

// ---- response surface -----------------------------------------------------------------------------------

function factorsByLetter() {
  return Object.fromEntries(state.surface.factors.map((f) => [f.letter, f]));
}

function currentGrid() {
  return state.surface.grids[Number($('#pair').value)];
}

function setupSurface() {
  const { surface } = state;
  const factors = factorsByLetter();
  const options = surface.grids.map((g, i) => el('option', { value: i }, `${g.x} × ${g.y} (${parameterLabel(factors[g.x].parameter)}, ${parameterLabel(factors[g.y].parameter)})`));
  $('#pair').replaceChildren(...options);
  // Fig. 8a: static friction against rolling friction, when the design has that pair.
  const preferred = surface.grids.findIndex((g) => factors[g.x].parameter === 'static_friction' && factors[g.y].parameter === 'rolling_friction');
  $('#pair').value = String(preferred >= 0 ? preferred : 0);
  state.model = verifiedPredictor(surface);
  setupHeld();
}

function setupHeld() {
  const grid = currentGrid();
  const heldLetters = Object.keys(grid.held);
  const control = $('#held-control');
  // The slider needs the model (checked against the server's grid) and exactly one held factor.
  control.hidden = !state.model || heldLetters.length !== 1;
  if (heldLetters.length === 0) return;
  const letter = heldLetters[0];
  const factor = factorsByLetter()[letter];
  const slider = $('#held');
  slider.min = factor.low;
  slider.max = factor.high;
  slider.step = (factor.high - factor.low) / 100;
  slider.value = grid.held[letter];
  $('#held-label').textContent = `${letter} (${parameterLabel(factor.parameter)})`;
}

function renderSurface() {
  const grid = currentGrid();
  const factors = factorsByLetter();
  const heldLetters = Object.keys(grid.held);
  let held = grid.held;
  let z = grid.z;
  const slider = $('#held');
  if (state.model && heldLetters.length === 1 && Number(slider.value) !== grid.held[heldLetters[0]]) {
    held = { [heldLetters[0]]: Number(slider.value) };
    z = gridValues(grid, state.model.predict, held);
  }
  if (heldLetters.length === 1) $('#held-value').textContent = num(held[heldLetters[0]], 3);
  const optimum = state.surface.optimum;
  const onSlice = (setting) => heldLetters.every((l) => Math.abs(setting.actual[l] - held[l]) <= 1e-9 * (1 + Math.abs(held[l])));
  const best = optimum.best
    ? { x: optimum.best.actual[grid.x], y: optimum.best.actual[grid.y], z: optimum.best.predicted_deg, text: settingText(optimum.best), on: onSlice(optimum.best) }
    : null;
  const solutions = (optimum.solution_set ?? []).map((s) => ({ x: s.actual[grid.x], y: s.actual[grid.y], text: settingText(s) }));
  const marks = { best, solutions };
  const heldText = heldLetters.map((l) => `${l} (${parameterLabel(factors[l].parameter)}) = ${num(held[l], 3)}`).join(', ');
  const notes = [`Fitted angle with ${heldText || 'no factor held'}${onSlice(optimum.best ?? { actual: held }) ? ', the optimum’s value' : ''}.`];
  notes.push('Contours: the red line is the target, dotted red lines the band; the star is the optimum' +
    (solutions.length ? `, white dots the solution set (${solutions.length} settings on the target, drawn at their ${grid.x} and ${grid.y}; ${heldLetters.join(', ')} varies along it).` : '.'));
  if (!state.model) notes.push('The held factor stays where the server put it: the page could not reproduce the server’s grid from the coefficients.');
  $('#surface-note').textContent = notes.join(' ');

  if (!havePlotly()) {
    plotMessage($('#surface-plot'), 'plotly.js is missing: run scripts/setup (it installs web/node_modules).');
    plotMessage($('#contour-plot'), 'plotly.js is missing.');
    return;
  }
  if (haveWebGl()) drawSurface($('#surface-plot'), grid, factors, z, { best: best && best.on ? best : null });
  else plotMessage($('#surface-plot'), 'The 3D surface needs WebGL, which this browser does not offer; the contour map beside it shows the same grid.');
  drawContour($('#contour-plot'), grid, factors, z, marks, target());
}

// ---- verification ---------------------------------------------------------------------------------------

function renderVerification() {
  const report = verificationReport();
  $('#verification-card').hidden = !report;
  if (!report) return;
  const t = report.t_test;
  const eq = report.equivalence;
  $('#verification-runs').replaceChildren(
    el('thead', {}, el('tr', {}, el('th', {}, 'Run'), el('th', { class: 'num' }, 'Seed'), el('th', { class: 'num' }, 'Angle'), el('th', {}, ''))),
    el('tbody', {},
      (report.runs ?? []).map((r, i) => el('tr', { class: 'clickable', onclick: () => selectHeapRun(r.run_id, true) },
        el('td', {}, el('strong', {}, `V${i + 1}`), el('span', { class: 'muted' }, ` #${r.run_id}`)), el('td', { class: 'num' }, r.seed),
        el('td', { class: 'num' }, r.heap === false ? 'no heap' : deg(r.angle_of_repose_deg)), el('td', {}, inBand(r.angle_of_repose_deg)))),
      el('tr', { class: 'total' }, el('td', {}, 'Mean ± sd'), el('td', {}), el('td', { class: 'num' }, `${deg(report.mean_deg)} ± ${num(report.sd_deg)}`), el('td', {}))));
  const rows = [];
  if (t) {
    rows.push(['Test', t.test], ['Difference from the lab', `${deg(t.difference_deg)} (${Math.round((t.confidence ?? 0.95) * 100)}% CI ${num(t.confidence_interval_deg?.[0])} … ${num(t.confidence_interval_deg?.[1])})`],
      ['t', num(t.t, 3)], ['Degrees of freedom', num(t.df, 1)], ['p-value (two-tailed)', pValue(t.p)]);
  }
  if (eq) {
    rows.push(['Equivalence (TOST)', `${eq.method ?? 'TOST'}, margin ± ${num(eq.margin_deg)}°`],
      [`${Math.round((eq.interval_confidence ?? 0.9) * 100)}% interval of the difference`, `${num(eq.interval_deg?.[0])} … ${num(eq.interval_deg?.[1])}°`],
      ['TOST p-value', pValue(eq.p)]);
  }
  $('#verification-tests').replaceChildren(el('tbody', {}, rows.map(([k, v]) => el('tr', {}, el('td', {}, k), el('td', { class: 'num' }, v)))));
  const verdicts = [];
  if (t) verdicts.push(t.p < (eq?.alpha ?? 0.05) ? `The simulated angles differ significantly from the lab (p = ${pValue(t.p)}).` : `No significant difference from the lab (p = ${pValue(t.p)}); on its own that says little with ${report.n} runs.`);
  if (eq) verdicts.push(eq.equivalent ? `Equivalent to the lab within ± ${num(eq.margin_deg)}° (TOST p = ${pValue(eq.p)}).` : `Equivalence within ± ${num(eq.margin_deg)}° is not shown (TOST p = ${pValue(eq.p)}).`);
  $('#verification-verdict').replaceChildren(el('div', { class: `callout ${eq?.equivalent ? '' : 'warn'}` }, verdicts.join(' ')));
}

// ---- lateral: the sleeper pushed through its bed ---------------------------------------------------------

async function renderLateral() {
  // A lateral job's result, or the lateral test a calibration ended with at its optimum.
  const result = state.job?.kind === 'lateral' ? state.job.result : state.job?.result?.lateral ?? null;
  $('#lateral-card').hidden = !result;
  if (!result) return;
  if (!state.lateralRun) state.lateralRun = await getJson(`/runs/${result.run_id}`);
  const run = state.lateralRun.result;
  const node = $('#lateral-plot');
  if (!havePlotly()) plotMessage(node, 'plotly.js is missing: run scripts/setup (it installs web/node_modules).');
  else drawLateral(node, run.curve, run.resistance, run.measured?.rounds ?? []);
  const share = run.share;
  const fraction = (f) => (f === null || f === undefined ? '–' : `${Math.round(f * 100)}%`);
  $('#lateral-readings').replaceChildren(
    el('thead', {}, el('tr', {}, el('th', {}, 'at'), el('th', { class: 'num' }, 'resistance'), el('th', { class: 'num' }, 'slope'))),
    el('tbody', {}, ...run.resistance.map((r) => el('tr', {},
      el('td', {}, `${num(r.displacement * 1000, 1)} mm`), el('td', { class: 'num' }, `${num(r.force, 1)} N`),
      el('td', { class: 'num' }, `${num(r.slope / 1000, 2)} N/mm`))),
    el('tr', {}, el('td', {}, 'plateau'), el('td', { class: 'num' }, `${num(run.plateau, 1)} N`), el('td', {}, ''))));
  const density = run.bed.bulk_density;
  const acceptance = run.acceptance;
  const fact = (label, value) => el('tr', {}, el('th', {}, label), el('td', {}, value));
  // Results made before the porosity was reported have none.
  const porosity = (value) => (value === undefined ? '' : ` · porosity ${num(value, 2)}`);
  $('#lateral-bed').replaceChildren(el('tbody', {},
    fact('Share over the plateau', `base ${fraction(share.base_fraction)} · cribs ${fraction(share.cribs_fraction)} · shoulder ${fraction(share.shoulder_fraction)}`),
    fact('Surface layer', `${num(density.surface_layer, 0)} kg/m³ (target ${num(density.target_surface_layer, 0)})${porosity(density.surface_layer_porosity)}`),
    fact('Whole bed', `${num(density.whole_bed, 0)} kg/m³${porosity(density.whole_bed_porosity)} · ${run.bed.clump_count} clumps`),
    fact('Acceptance at 2 mm', `${num(acceptance.resistance_at_2mm, 0)} N (${acceptance.source}): ${acceptance.met === null ? 'not read' : acceptance.met ? 'met' : 'not met'}`),
    fact('Cell', run.bed.cell),
    ...(run.measured?.rounds ?? []).map((r) => fact(`Measured round ${r.test}`, roundSummary(r)))));
  // Results made before the section was named have none to draw.
  $('#lateral-section-figure').hidden = !run.bed.section_cut;
  if (run.bed.section_cut) loadHeap($('#lateral-section'), result.run_id, 'front', 'final', run.bed.section_cut);
}

/** A measured round against the curve: its RMSE over the common stretch and the resistance at 2 mm. */
function roundSummary(round) {
  const parts = [];
  if (round.rmse === null) parts.push('no reading within the simulated curve');
  else parts.push(`RMSE ${num(round.rmse, 1)} N over ${round.points_compared} readings (${num(round.compared_from * 1000, 1)}–${num(round.compared_to * 1000, 1)} mm)`);
  const at2 = round.resistance_at_2mm;
  if (at2.measured !== null) parts.push(`at 2 mm ${num(at2.measured, 0)} N measured, ${num(at2.simulated, 0)} N simulated`);
  if (round.differing_fields?.length) parts.push(`declares other ${round.differing_fields.join(', ')}`);
  return parts.join(' · ');
}

// ---- loop: the model against measured data ---------------------------------------------------------------

const OBSERVABLES = {
  angle_of_repose_deg: ['angle', '°', 1], height_m: ['H', 'cm', 100], mean_radius_m: ['mean L', 'cm', 100],
  resistance_at_2mm_n: ['resistance at 2 mm', 'N', 1], plateau_n: ['plateau', 'N', 1],
};

/** A residual-scale number with the observable's unit (lengths in cm, as the lab reads them; forces in N). */
function observableValue(observable, value, digits = 2) {
  const [, unit, scale] = OBSERVABLES[observable] ?? [observable, '', 1];
  return value === null || value === undefined ? '–' : `${num(value * scale, digits)} ${unit}`;
}

function renderLoop() {
  const report = state.job?.kind === 'loop' ? state.job.result : null;
  $('#loop-card').hidden = !report;
  if (!report) return;
  const comparison = report.comparison;
  const verdict = comparison?.verdict ?? (report.beyond_noise ? 'The model misses something these data show.' : 'No residual beyond the noise of these data.');
  $('#loop-verdict').replaceChildren(el('div', { class: `callout ${comparison?.named || report.beyond_noise ? 'warn' : ''}` }, verdict));
  $('#loop-residuals').replaceChildren(
    el('thead', {}, el('tr', {}, el('th', {}, 'Condition'), el('th', {}, 'Observable'), el('th', { class: 'num' }, 'Measured'),
      el('th', { class: 'num' }, 'Predicted'), el('th', { class: 'num' }, 'Residual ± se'), el('th', { class: 'num' }, 'p'))),
    el('tbody', {}, report.residuals.map((r) => el('tr', {},
      el('td', {}, r.condition), el('td', {}, OBSERVABLES[r.observable]?.[0] ?? r.observable),
      el('td', { class: 'num' }, `${observableValue(r.observable, r.measured_mean)} (${r.measured_n})`),
      el('td', { class: 'num' }, `${observableValue(r.observable, r.predicted_mean)} (${r.predicted_n})`),
      el('td', { class: 'num' }, `${observableValue(r.observable, r.residual)} ± ${observableValue(r.observable, r.standard_error)}`),
      el('td', { class: 'num' }, pValue(r.p))))));
  $('#loop-family').textContent = `(Holm over ${report.tests.length}, alpha ${report.alpha})`;
  $('#loop-tests').replaceChildren(
    el('thead', {}, el('tr', {}, el('th', {}, 'Test'), el('th', {}, 'Observable'), el('th', { class: 'num' }, 'Estimate'),
      el('th', { class: 'num' }, 'p (Holm)'), el('th', { class: 'num' }, 'Detectable'), el('th', {}, ''))),
    el('tbody', {}, report.tests.map((t) => el('tr', {},
      el('td', {}, t.covariate ? `${t.kind} in ${t.covariate}` : t.kind), el('td', {}, OBSERVABLES[t.observable]?.[0] ?? t.observable),
      el('td', { class: 'num' }, num(t.estimate, 4)), el('td', { class: 'num' }, pValue(t.p_holm)),
      el('td', { class: 'num' }, t.detectable === null || t.detectable === undefined ? '–' : num(t.detectable, 4)),
      el('td', {}, t.beyond_noise ? el('span', { class: 'badge no' }, 'beyond noise') : '')))));
  const candidates = comparison?.candidates ?? [];
  $('#loop-candidates').replaceChildren(
    el('thead', {}, el('tr', {}, el('th', {}, 'Candidate'), el('th', { class: 'num' }, 'Declared'), el('th', { class: 'num' }, 'Fitted [95%]'),
      el('th', { class: 'num' }, 'Evidence'), el('th', { class: 'num' }, 'p (Holm)'), el('th', { class: 'num' }, 'Detectable change'),
      el('th', { class: 'num' }, 'Held-out χ² before → after'))),
    el('tbody', {}, candidates.length === 0 ? el('tr', {}, el('td', { class: 'muted', colspan: 7 }, 'No candidates were compared.'))
      : candidates.map((c) => el('tr', { class: c.name === comparison.named ? 'selected' : '' },
        el('td', {}, c.name, c.name === comparison.named ? el('span', { class: 'badge yes' }, ' named') : ''),
        el('td', { class: 'num' }, c.alternative ? 'as declared' : num(c.declared, 3)),
        el('td', { class: 'num', title: c.alternative ? 'the weight of the alternative’s effect (1: the alternative whole)' : '' },
          `${num(c.best, 3)} [${num(c.interval?.[0], 3)}, ${num(c.interval?.[1], 3)}]${c.alternative ? ' of it' : ''}`),
        el('td', { class: 'num' }, num(c.evidence, 2)), el('td', { class: 'num' }, pValue(c.p_holm)), el('td', { class: 'num' }, num(c.detectable_change, 3)),
        el('td', { class: 'num' }, `${num(c.held_out_chi2_before, 1)} → ${num(c.held_out_chi2_after, 1)}`)))));
  const effect = report.effect_added;
  $('#loop-effect').replaceChildren(effect ? el('div', {},
    el('h3', {}, effect.knob.alternative ? `With ${effect.knob.name} (the alternative whole), fresh seeds`
      : `With ${effect.knob.pointer} = ${num(effect.knob.value, 3)}, fresh seeds`),
    el('table', { class: 'data facts' }, el('tbody', {}, Object.entries(effect.rms_residual).map(([o, v]) => el('tr', {},
      el('td', {}, `rms residual of ${OBSERVABLES[o]?.[0] ?? o}`), el('td', { class: 'num' }, `${observableValue(o, v.before)} → ${observableValue(o, v.after)}`))))),
    el('div', { class: `callout ${effect.beyond_noise ? 'warn' : ''}` }, effect.beyond_noise ? 'Something is still beyond the noise.' : 'The residuals are now within the noise.'),
  ) : '', el('p', { class: 'footnote' }, `${report.cost?.runs ?? '?'} DEM runs, seeds ${(report.seeds ?? []).join(', ')}.${sharedSeeds(comparison)}`));
}

/** What the shared seeds leave of a sensitivity's variance, per observable, as the report measured it. */
function sharedSeeds(comparison) {
  const ratios = Object.entries(comparison?.common_random_numbers?.mean_variance_ratio ?? {}).filter(([, v]) => v !== null);
  if (!ratios.length) return '';
  return ` Shared seeds leave ${ratios.map(([o, v]) => `${num(v, 2)} of the variance of a sensitivity of ${OBSERVABLES[o]?.[0] ?? o}`).join(', ')} (1: nothing cancels).`;
}

// ---- heap pictures --------------------------------------------------------------------------------------

/** Whether the job's runs are lateral beds (a lateral job, or a loop on lateral rounds), not heaps. */
function pushesBeds() {
  return state.job?.kind === 'lateral' || (state.job?.kind === 'loop' && state.job?.request?.data?.tests?.[0]?.kind === 'lateral');
}

function heapRuns() {
  return state.runs.filter((r) => r.state === 'succeeded');
}

function selectHeapRun(runId, scroll = false) {
  state.heapRun = runId;
  $('#heap-run').value = String(runId);
  for (const tr of document.querySelectorAll('#runs tr[data-run-id]')) tr.classList.toggle('selected', Number(tr.dataset.runId) === runId);
  renderHeaps();
  if (scroll) $('#heaps-card').scrollIntoView({ behavior: 'smooth', block: 'start' });
}

function renderHeapOptions() {
  // A lateral run keeps the bed ready to push and the bed after it, not a heap's moments.
  const moments = $('#heap-time');
  if (pushesBeds() && !moments.querySelector('option[value="bed"]')) {
    moments.replaceChildren(el('option', { value: 'bed' }, 'bed, ready to push'), el('option', { value: 'final', selected: '' }, 'after the push'));
    moments.value = 'final';
    $('#heaps-card h2').textContent = 'Bed';
  }
  const runs = heapRuns();
  const select = $('#heap-run');
  const options = runs.map((r) => el('option', { value: r.id }, `${runLabel(r)} · run #${r.id}${pushesBeds() ? '' : r.heap ? ` · ${deg(r.angle_of_repose_deg)}` : ' · no heap'}`));
  if (select.options.length !== options.length) select.replaceChildren(...options);
  if (state.heapRun === null && runs.length) {
    const first = runs.find((r) => r.stage === 'verification' && r.heap) ?? runs.find((r) => r.heap) ?? runs[0];
    selectHeapRun(first.id);
  } else if (state.heapRun !== null) {
    select.value = String(state.heapRun);
  }
  if (!runs.length) {
    for (const id of ['#heap-front', '#heap-top']) $(id).replaceChildren(el('div', { class: 'plot-message' }, 'No finished run yet.'));
  }
}

/**
 * Loads one picture, of the slab `cut` alone when given; its caption names the snapshot the server used
 * (X-Ballast-Snapshot).
 */
async function loadHeap(node, runId, view, t, cut = null) {
  const url = snapshotUrl(runId, { view, t, size: '800x600', cut });
  const what = cut ? `${view} view of the section ${cut}` : `${view} view`;
  const img = el('img', { alt: `run ${runId}, ${what}`, 'data-view': view, 'data-run-id': runId, 'data-src': url });
  const caption = el('figcaption', {}, `${what} · loading…`);
  node.replaceChildren(el('figure', {}, img, caption));
  try {
    const response = await fetchWithToken(url);
    if (!response.ok) {
      const problem = await response.json().catch(() => null);
      throw new ApiError(response.status, problem, `HTTP ${response.status}`);
    }
    const used = response.headers.get('X-Ballast-Snapshot');
    const blob = await response.blob();
    if (img.dataset.objectUrl) URL.revokeObjectURL(img.dataset.objectUrl);
    img.dataset.objectUrl = URL.createObjectURL(blob);
    img.src = img.dataset.objectUrl;
    await img.decode().catch(() => {});
    caption.textContent = `${what} · ${used ?? t}`;
  } catch (error) {
    node.replaceChildren(el('div', { class: 'plot-message' }, `${what}: ${error.message}`));
  }
}

function renderHeaps() {
  const runId = state.heapRun;
  if (runId === null) return;
  const t = $('#heap-time').value;
  const key = `${runId}/${t}`;
  if (key === state.heapKey) return;
  state.heapKey = key;
  loadHeap($('#heap-front'), runId, 'front', t);
  loadHeap($('#heap-top'), runId, 'top', t);
}

// ---- loading and polling --------------------------------------------------------------------------------

async function loadSurface() {
  if (state.job.kind !== 'calibration' || !state.job.links.surface || state.surface) return;
  try {
    state.surface = await getJson(`/jobs/${jobId}/surface`);
  } catch (error) {
    // 409: not fitted yet; 404: a calibration that stopped before its fit has none.
    if (error instanceof ApiError && (error.status === 409 || error.status === 404)) return;
    throw error;
  }
  $('#fit').hidden = false;
  $('#surface-card').hidden = false;
  renderEquation();
  renderAnova();
  renderStatistics();
  setupSurface();
  renderSurface();
}

async function refresh() {
  const [job, runs] = await Promise.all([getJson(`/jobs/${jobId}`), getJson(`/jobs/${jobId}/runs`)]);
  const changed = JSON.stringify([job.state, job.progress, runs.runs]) !== JSON.stringify([state.job?.state, state.job?.progress, state.runs]);
  state.job = job;
  state.runs = runs.runs;
  renderHeader();
  if (changed) {
    renderRuns();
    renderAngles();
    renderHeapOptions();
  }
  await loadSurface();
  renderSummary();
  renderVerification();
  renderLoop();
  await renderLateral();
}

async function poll() {
  try {
    await refresh();
    $('#job-error').hidden = !state.job.error;
  } catch (error) {
    const box = $('#job-error');
    box.hidden = false;
    box.textContent = error instanceof ApiError && error.status === 404 ? `There is no job ${jobId}.` : `Cannot load the job: ${error.message}. Retrying…`;
    if (error instanceof ApiError && error.status === 404) return;
  }
  if (!state.job || !FINAL_STATES.has(state.job.state)) setTimeout(poll, POLL_MS);
}

$('#pair').addEventListener('change', () => { setupHeld(); renderSurface(); });
$('#held').addEventListener('input', renderSurface);
$('#held-reset').addEventListener('click', () => { setupHeld(); renderSurface(); });
$('#heap-run').addEventListener('change', (e) => selectHeapRun(Number(e.target.value)));
$('#heap-time').addEventListener('change', renderHeaps);
for (const radio of document.querySelectorAll('input[name="coding"]')) radio.addEventListener('change', renderEquation);
$('#cancel').addEventListener('click', async () => {
  if (!confirm(`Cancel job #${jobId}? Queued runs are dropped and running runs stop.`)) return;
  try {
    await postJson(`/jobs/${jobId}/cancel`, {});
  } catch (error) {
    alert(error.message);
  }
  poll();
});

if (!Number.isInteger(jobId) || jobId < 1) {
  $('#job-error').hidden = false;
  $('#job-error').textContent = 'No job id: open this page as job.html?id=N (from the job list).';
} else {
  // plotly.js is a deferred classic script; module scripts run after it.
  poll();
}
