#!/usr/bin/env node
// The web page in a real browser: Debian's Chromium, headless, driven by playwright-core, against the real
// `ballast serve` on copies of the finished tiny calibration (the [fixture] case of tests/server leaves its
// database and data folder in BUILD/tests/fixtures). Registered with CTest in tests/CMakeLists.txt.
//
//   node tests/web/job_page_test.mjs --ballast BUILD/cli/ballast --web web --fixture BUILD/tests/fixtures \
//        --artifacts BUILD/tests/web-artifacts
//
// Checks: the job list shows the job with its progress; the job page shows the 15 design runs, the ANOVA table
// (Table 4) with the server's figures, a 3D surface and a contour plot, and heap pictures that loaded; the form,
// submitted with a bad restitution, shows the server's error beside that field; a lateral job run live on a
// server of its own shows its force-displacement curve and readings; the loop job that the loop job test of
// tests/jobs leaves (BUILD/tests/fixtures/loop_job.db) shows its verdict, residuals, tests, candidates and
// added effect. Screenshots go to --artifacts.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';

const CHROMIUM = '/usr/bin/chromium';
const CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run'];

function parseArgs(argv) {
  const args = {};
  for (let i = 0; i < argv.length; i += 2) {
    if (!argv[i].startsWith('--') || argv[i + 1] === undefined) throw new Error(`bad argument ${argv[i]}: expected --name value pairs`);
    args[argv[i].slice(2)] = argv[i + 1];
  }
  for (const name of ['ballast', 'web', 'fixture', 'artifacts']) if (!args[name]) throw new Error(`--${name} is required`);
  return args;
}

const args = parseArgs(process.argv.slice(2));
let passed = 0;
let failed = 0;

/** One named check; a failure is reported and counted, and the test goes on where it can. */
async function check(name, body) {
  try {
    await body();
    passed += 1;
    console.log(`ok: ${name}`);
  } catch (error) {
    failed += 1;
    console.log(`FAILED: ${name}\n  ${String(error.message || error).split('\n').join('\n  ')}`);
  }
}

function assert(condition, message) {
  if (!condition) throw new Error(message);
}

/** Fails the whole test at once, with the reason. */
function fatal(message) {
  console.error(`web test: ${message}`);
  console.log(`${passed} passed, ${failed + 1} failed`);
  process.exit(1);
}

// ---- what the test needs ----------------------------------------------------------------------------------

const fixtureDb = path.join(args.fixture, 'tiny_calibration.db');
const fixtureData = path.join(args.fixture, 'tiny_calibration_data');
if (!fs.existsSync(fixtureDb) || !fs.existsSync(path.join(fixtureData, 'runs'))) {
  fatal(`the tiny calibration fixture is missing (${fixtureDb} and ${fixtureData}/runs): it is made by the ` +
    'test "server:tiny calibration end to end (web fixture)", which ctest runs first (FIXTURES_REQUIRED tiny_calibration)');
}
if (!fs.existsSync(args.ballast)) fatal(`no ballast executable at ${args.ballast}`);
if (!fs.existsSync(CHROMIUM)) fatal(`${CHROMIUM} is missing: scripts/setup installs Debian's chromium package`);
let chromium;
try {
  const requireFromWeb = createRequire(path.join(path.resolve(args.web), 'package.json'));
  ({ chromium } = requireFromWeb('playwright-core'));
} catch (error) {
  fatal(`playwright-core is not installed in ${args.web}/node_modules (scripts/setup runs npm ci there): ${error.message}`);
}
if (!fs.existsSync(path.join(args.web, 'node_modules', 'plotly.js-dist-min', 'plotly.min.js'))) {
  fatal(`plotly.js-dist-min is not installed in ${args.web}/node_modules (scripts/setup runs npm ci there)`);
}

fs.mkdirSync(args.artifacts, { recursive: true });
for (const old of fs.readdirSync(args.artifacts)) if (old.endsWith('.png') || old.endsWith('.log')) fs.rmSync(path.join(args.artifacts, old));
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ballast-web-test-'));
const db = path.join(work, 'jobs.db');
const data = path.join(work, 'data');
fs.copyFileSync(fixtureDb, db);
fs.cpSync(fixtureData, data, { recursive: true });

// ---- the server -------------------------------------------------------------------------------------------

/**
 * `ballast serve` on a free loopback port (--port 0); by default on the fixture's copy with no workers (its job
 * is finished).
 */
function startServer({ dbFile = db, dataDir = data, workers = 0, logName = 'serve.log' } = {}) {
  const log = fs.openSync(path.join(args.artifacts, logName), 'w');
  const child = spawn(args.ballast, ['serve', '--db', dbFile, '--data', dataDir, '--port', '0', '--workers', String(workers),
    '--web', path.resolve(args.web)], { stdio: ['ignore', log, 'pipe'] });
  return new Promise((resolve, reject) => {
    let text = '';
    const timer = setTimeout(() => { child.kill('SIGKILL'); reject(new Error(`ballast serve did not start in 20 s:\n${text}`)); }, 20000);
    child.stderr.on('data', (chunk) => {
      text += chunk;
      fs.writeSync(log, chunk);
      const match = text.match(/listening on (http:\/\/127\.0\.0\.1:\d+)/);
      if (match) {
        clearTimeout(timer);
        resolve({ child, base: match[1] });
      }
    });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`ballast serve exited with ${code}:\n${text}`)); });
  });
}

let server;
try {
  server = await startServer();
} catch (error) {
  fatal(error.message);
}
const { base } = server;
console.log(`ballast serve at ${base} on a copy of ${fixtureDb}`);
const api = async (p) => (await fetch(`${base}/api/v1${p}`)).json();

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'ballast-chromium-'));
const started = Date.now();
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: CHROMIUM, headless: true, args: CHROMIUM_FLAGS, viewport: { width: 1280, height: 900 },
});
const page = context.pages()[0] ?? (await context.newPage());
// Script errors, and answers of 400 and over other than the form's refused POSTs (which the test makes).
const pageErrors = [];
page.on('pageerror', (error) => pageErrors.push(error.message));
page.on('response', (response) => {
  const refusedPost = response.request().method() === 'POST' && response.url().endsWith('/api/v1/jobs');
  if (response.status() >= 400 && !refusedPost) pageErrors.push(`${response.status()} from ${response.request().method()} ${response.url()}`);
});
const shot = (name, options = {}) => page.screenshot({ path: path.join(args.artifacts, `${name}.png`), ...options });

try {
  const jobs = await api('/jobs');
  const job = jobs.jobs.find((j) => j.kind === 'calibration' && j.state === 'succeeded');
  if (!job) fatal(`the fixture has no succeeded calibration: ${JSON.stringify(jobs).slice(0, 400)}`);
  const [runs, surface] = await Promise.all([api(`/jobs/${job.id}/runs`), api(`/jobs/${job.id}/surface`)]);

  // ---- the job list ---------------------------------------------------------------------------------------
  await check('the job list at / shows the calibration, its state and its progress', async () => {
    await page.goto(`${base}/`);
    const row = page.locator(`#jobs tr[data-job-id="${job.id}"]`);
    await row.waitFor({ timeout: 15000 });
    const text = await row.innerText();
    assert(text.includes(job.name), `row lacks the job's name: ${text}`);
    assert(text.includes('succeeded'), `row lacks the state: ${text}`);
    assert(text.includes(`${job.progress.runs_done} / ${job.progress.runs_total} runs`), `row lacks the progress: ${text}`);
    await shot('jobs');
  });
  await check('the job list polls: a refresh without reload updates its time stamp', async () => {
    const first = await page.locator('#jobs-status').innerText();
    await page.waitForFunction((before) => document.querySelector('#jobs-status').textContent !== before, first, { timeout: 10000 });
  });

  // ---- the job page ---------------------------------------------------------------------------------------
  await page.goto(`${base}/job.html?id=${job.id}`);
  await check('the job page lists the 15 design runs and the verification runs', async () => {
    await page.locator('#runs tr[data-stage="design"]').first().waitFor({ timeout: 15000 });
    const design = await page.locator('#runs tr[data-stage="design"]').count();
    const verification = await page.locator('#runs tr[data-stage="verification"]').count();
    assert(design === 15, `${design} design rows, expected 15`);
    assert(verification === runs.runs.filter((r) => r.stage === 'verification').length, `${verification} verification rows`);
    const measured = runs.runs.find((r) => r.stage === 'design' && r.angle_of_repose_deg !== null);
    const cell = await page.locator(`#runs tr[data-run-id="${measured.id}"] td.angle`).innerText();
    assert(cell === `${measured.angle_of_repose_deg.toFixed(2)}°`, `run ${measured.id} shows ${cell}, the API says ${measured.angle_of_repose_deg}`);
    // A run without a heap says why when pointed at (the fixture's tiny heaps give a few).
    const noHeap = runs.runs.find((r) => r.state === 'succeeded' && !r.heap);
    if (noHeap) {
      assert(typeof noHeap.heap_reason === 'string' && noHeap.heap_reason.length > 0, `run ${noHeap.id} has no heap_reason in the API`);
      const title = await page.locator(`#runs tr[data-run-id="${noHeap.id}"] td.angle`).getAttribute('title');
      assert(title === noHeap.heap_reason, `run ${noHeap.id}'s cell says '${title}', the API '${noHeap.heap_reason}'`);
    }
  });
  await check('the ANOVA table (Table 4) shows the model, every term, residual and total with the server\'s figures', async () => {
    const model = page.locator('#anova tr[data-source="Model"]');
    await model.waitFor({ timeout: 15000 });
    const cells = await model.locator('td').allInnerTexts();
    assert(cells[1] === surface.anova.model.ss.toFixed(2), `model SS ${cells[1]}, API ${surface.anova.model.ss}`);
    assert(Number(cells[2]) === surface.anova.model.df, `model df ${cells[2]}, API ${surface.anova.model.df}`);
    const termRows = await page.locator('#anova tbody tr.sub:not([data-source="Lack of fit"]):not([data-source="Pure error"])').count();
    const expected = Object.keys(surface.anova.terms).length;
    assert(termRows === expected, `${termRows} term rows, expected ${expected}`);
    for (const source of ['Residual error', 'Total']) assert(await page.locator(`#anova tr[data-source="${source}"]`).count() === 1, `no ${source} row`);
    const equation = await page.locator('#equation').innerText();
    assert(equation.startsWith('θ = '), `equation reads ${equation}`);
    // The lack-of-fit check under the table says what the server found, p and all.
    const lof = surface.selection.lack_of_fit_check;
    assert(lof, 'the surface has no lack_of_fit_check');
    const note = await page.locator('#lack-of-fit-note').innerText();
    assert(note.startsWith('Lack of fit'), `lack-of-fit note reads '${note}'`);
    if (lof.widened) assert(note.includes(lof.widened.candidates), `note '${note}' does not name the ${lof.widened.candidates} candidates`);
  });
  await check('the response surface is drawn in 3D and as contours with the optimum marked', async () => {
    await page.waitForFunction(() => document.querySelector('#surface-plot')?.data?.[0]?.type === 'surface', null, { timeout: 20000 });
    const drawn = await page.evaluate(() => {
      const surfaceNode = document.querySelector('#surface-plot');
      const contour = document.querySelector('#contour-plot');
      return {
        canvas: surfaceNode.querySelectorAll('canvas').length,
        rows: surfaceNode.data[0].z.length,
        contourType: contour.data?.[0]?.type,
        optimum: contour.data?.some((t) => t.name === 'optimum'),
      };
    });
    assert(drawn.canvas > 0, 'no WebGL canvas in the surface plot');
    assert(drawn.rows === surface.grids[0].y_values.length, `surface has ${drawn.rows} rows`);
    assert(drawn.contourType === 'contour', `contour plot is ${drawn.contourType}`);
    assert(drawn.optimum, 'the optimum is not marked on the contour map');
    const pairs = await page.locator('#pair option').count();
    assert(pairs === surface.grids.length, `${pairs} factor pairs offered, the surface has ${surface.grids.length} grids`);
  });
  await check('the angle plot shows every run against the lab band', async () => {
    const points = await page.evaluate(() => document.querySelector('#angles-plot').data.reduce((n, t) => n + t.y.length, 0));
    const measured = runs.runs.filter((r) => r.angle_of_repose_deg !== null).length;
    assert(points === measured, `${points} points, ${measured} runs with an angle`);
  });
  await check('the verification shows its angles and the t test', async () => {
    const text = await page.locator('#verification-card').innerText();
    const report = job.result.verification;
    assert(text.includes(report.t_test.test), `no test name in: ${text.slice(0, 300)}`);
    for (const a of report.angles_deg) assert(text.includes(`${a.toFixed(2)}°`), `angle ${a} missing`);
  });
  await check('heap pictures of a run load from /api/v1/runs/{id}/snapshot.png (front and top)', async () => {
    await page.waitForFunction(() => [...document.querySelectorAll('.heap img')].filter((i) => i.complete && i.naturalWidth > 0).length === 2,
      null, { timeout: 60000 });
    const images = await page.evaluate(() => [...document.querySelectorAll('.heap img')].map((i) => ({
      width: i.naturalWidth, height: i.naturalHeight, src: i.dataset.src, caption: i.closest('figure').querySelector('figcaption').textContent,
    })));
    for (const image of images) {
      assert(image.width === 800 && image.height === 600, `picture is ${image.width} x ${image.height}, asked for 800x600`);
      assert(/^\/api\/v1\/runs\/\d+\/snapshot\.png\?view=(front|top)&t=final&size=800x600$/.test(image.src), `picture from ${image.src}`);
      assert(/final/.test(image.caption), `caption does not name the snapshot: ${image.caption}`);
    }
  });
  await check('screenshots of the job page', async () => {
    await shot('job', { fullPage: true });
    await page.locator('#surface-card').screenshot({ path: path.join(args.artifacts, 'job-surface.png') });
    await page.locator('#fit').screenshot({ path: path.join(args.artifacts, 'job-anova.png') });
  });
  await check('choosing the filled moment loads that snapshot', async () => {
    await page.selectOption('#heap-time', 'filled');
    await page.waitForFunction(() => {
      const images = [...document.querySelectorAll('.heap img')];
      return images.length === 2 && images.every((i) => i.dataset.src.includes('t=filled') && i.naturalWidth > 0);
    }, null, { timeout: 60000 });
    await page.locator('#heaps-card').screenshot({ path: path.join(args.artifacts, 'job-heap-filled.png') });
  });

  // ---- the form ---------------------------------------------------------------------------------------------
  await check('a verification with restitution 2 shows the server\'s error beside the restitution field', async () => {
    await page.goto(`${base}/new.html`);
    await page.getByText('Verification', { exact: true }).click();
    await page.fill('#f-restitution', '2');
    const [response] = await Promise.all([
      page.waitForResponse((r) => r.url().endsWith('/api/v1/jobs') && r.request().method() === 'POST'),
      page.click('#submit'),
    ]);
    assert(response.status() === 400, `POST answered ${response.status()}`);
    const problem = await response.json();
    const error = problem.errors.find((e) => e.pointer === '/parameters/restitution');
    assert(error, `the server named no /parameters/restitution: ${JSON.stringify(problem)}`);
    const shown = page.locator('.field:has(#f-restitution) .field-error');
    await shown.waitFor({ timeout: 5000 });
    assert((await shown.innerText()) === error.detail, `beside the field: "${await shown.innerText()}", the server said "${error.detail}"`);
    assert((await page.getAttribute('#f-restitution', 'aria-invalid')) === 'true', 'the field is not marked invalid');
    await shot('form-error');
  });
  await check('a calibration with restitution limits up to 2 shows the server\'s error on that factor\'s row', async () => {
    await page.goto(`${base}/new.html`);
    await page.fill('#f-a-high', '2');
    const [response] = await Promise.all([
      page.waitForResponse((r) => r.url().endsWith('/api/v1/jobs') && r.request().method() === 'POST'),
      page.click('#submit'),
    ]);
    assert(response.status() === 400, `POST answered ${response.status()}`);
    const problem = await response.json();
    const error = problem.errors[0];
    assert(error.pointer.startsWith('/factors/0'), `the server named ${error.pointer}`);
    const shown = page.locator('tr[data-pointer="/factors/0"] .field-error, tr[data-pointer="/factors/0"] + * .field-error').first();
    await shown.waitFor({ timeout: 5000 });
    assert((await shown.innerText()) === error.detail, `on the row: "${await shown.innerText()}", the server said "${error.detail}"`);
    await shot('form-error-calibration');
  });
  await check('the refused requests made no job', async () => {
    const after = await api('/jobs');
    assert(after.total === jobs.total, `${after.total} jobs, ${jobs.total} before`);
  });
  // ---- a lateral job, run live on a server of its own with a worker ----------------------------------------
  await check('a lateral job\'s page plots the force against the displacement with its readings and the bed', async () => {
    const lateral = await startServer({ dbFile: path.join(work, 'lateral.db'), dataDir: path.join(work, 'lateral-data'), workers: 1,
      logName: 'serve-lateral.log' });
    try {
      const request = JSON.parse(fs.readFileSync(new URL('../data/jobs/tiny_lateral_job.json', import.meta.url), 'utf8'));
      // A round made up for the test, to be drawn beside the curve.
      request.measured = { units: 'mm', force_units: 'N', tests: [{ kind: 'lateral', test: 7, displacement: [0.5, 1, 2], force: [20, 30, 40] }] };
      const created = await (await fetch(`${lateral.base}/api/v1/jobs`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(request) })).json();
      let job;
      for (let waited = 0; waited < 240; waited += 1) {
        job = await (await fetch(`${lateral.base}${created.url}`)).json();
        if (['succeeded', 'failed', 'cancelled'].includes(job.state)) break;
        await new Promise((resolve) => setTimeout(resolve, 1000));
      }
      assert(job.state === 'succeeded', `the lateral job ended ${job.state}: ${job.error}`);
      await page.goto(`${lateral.base}/job.html?id=${job.id}`);
      await page.waitForFunction(() => document.querySelector('#lateral-plot')?.data?.length >= 4, null, { timeout: 20000 });
      const drawn = await page.evaluate(() => {
        const traces = document.querySelector('#lateral-plot').data;
        return { names: traces.map((t) => t.name), points: traces[0].x.length };
      });
      for (const name of ['total', 'base', 'cribs', 'shoulder', 'readings', 'measured round 7']) assert(drawn.names.includes(name), `no ${name} trace: ${drawn.names}`);
      const run = await (await fetch(`${lateral.base}/api/v1/runs/${job.result.run_id}`)).json();
      assert(drawn.points === run.result.curve.displacement.length, `${drawn.points} points, the curve has ${run.result.curve.displacement.length}`);
      const readings = await page.locator('#lateral-readings tbody tr').count();
      assert(readings === job.result.resistance.length + 1, `${readings} rows, expected the readings and the plateau`);
      const bed = await page.locator('#lateral-bed').innerText();
      assert(bed.includes('kg/m³') && bed.includes('shoulder'), `the bed facts read: ${bed}`);
      assert(bed.toLowerCase().includes('measured round 7') && bed.includes('RMSE'), `the bed facts do not give the round: ${bed}`);
      assert(await page.locator('#angles-card').isHidden(), 'a lateral job shows the angle card');
      const figure = await page.locator('[data-figure="resistance-2mm"] .value').innerText();
      const at2 = job.result.resistance.find((r) => r.displacement === 0.002);
      assert(figure === `${at2.force.toFixed(1)} N`, `the summary says ${figure}, the job ${at2.force}`);
      // The section through the middle sleeper, drawn by the server from the final snapshot.
      await page.waitForFunction(() => document.querySelector('#lateral-section img')?.naturalWidth > 0, null, { timeout: 30000 });
      const section = await page.locator('#lateral-section figcaption').innerText();
      assert(section.includes(`section ${run.result.bed.section_cut}`) && section.includes('final'), `the section's caption reads: ${section}`);
      await page.locator('#lateral-card').screenshot({ path: path.join(args.artifacts, 'job-lateral.png') });
    } finally {
      lateral.child.kill('SIGTERM');
    }
  });

  // ---- a finished loop job, from the loop job test's database (the loop_job fixture) -------------------------
  await check('a loop job\'s page gives the verdict, the residuals, their tests, the candidates and the effect added', async () => {
    const loopDb = path.join(work, 'loop.db');
    const loopData = path.join(work, 'loop-data');
    assert(fs.existsSync(path.join(args.fixture, 'loop_job.db')), `the loop job fixture (${args.fixture}/loop_job.db) is missing: ` +
      'the loop job test of tests/jobs makes it, which ctest runs first (FIXTURES_REQUIRED loop_job)');
    fs.copyFileSync(path.join(args.fixture, 'loop_job.db'), loopDb);
    fs.cpSync(path.join(args.fixture, 'loop_job_data'), loopData, { recursive: true });
    const loop = await startServer({ dbFile: loopDb, dataDir: loopData, logName: 'serve-loop.log' });
    try {
      const listed = await (await fetch(`${loop.base}/api/v1/jobs?kind=loop&state=succeeded`)).json();
      assert(listed.jobs.length === 1, `the loop fixture holds ${listed.jobs.length} finished loop jobs`);
      const job = await (await fetch(`${loop.base}${listed.jobs[0].url}`)).json();
      const report = job.result;
      await page.goto(`${loop.base}/job.html?id=${job.id}`);
      await page.locator('#loop-card').waitFor({ state: 'visible', timeout: 20000 });
      const verdict = await page.locator('#loop-verdict').innerText();
      assert(verdict === report.comparison.verdict, `the verdict reads "${verdict}", the job's "${report.comparison.verdict}"`);
      const residuals = await page.locator('#loop-residuals tbody tr').count();
      assert(residuals === report.residuals.length, `${residuals} residual rows, the job has ${report.residuals.length}`);
      const tests = await page.locator('#loop-tests tbody tr').count();
      assert(tests === report.tests.length, `${tests} test rows, the job has ${report.tests.length}`);
      const named = await page.locator('#loop-candidates tbody tr.selected').innerText();
      assert(named.includes(report.comparison.named) && named.includes('named'), `the named candidate's row reads: ${named}`);
      const effect = await page.locator('#loop-effect').innerText();
      assert(effect.includes(`With ${report.effect_added.knob.pointer} = `) && effect.includes('rms residual'),
        `the effect added reads: ${effect}`);
      assert(effect.includes(`${report.cost.runs} DEM runs`), `the cost reads: ${effect}`);
      assert(await page.locator('#angles-card').isHidden(), 'a loop job shows the angle card');
      await page.locator('#loop-card').screenshot({ path: path.join(args.artifacts, 'job-loop.png') });

      // The same job as if its named effect were a discrete alternative (the jack's loading): the page gives
      // the candidate's declared value as "as declared", its fit as a weight, and the effect as added whole.
      const jacked = structuredClone(job);
      const candidate = jacked.result.comparison.candidates.find((c) => c.name === report.comparison.named);
      Object.assign(candidate, { name: 'jack loading', alternative: { push: { control: 'force', load_steps: [5, 10] } }, added: 1 });
      jacked.result.comparison.named = 'jack loading';
      jacked.result.effect_added.knob = { name: 'jack loading', pointer: '/push/control', value: 1, alternative: candidate.alternative };
      await page.route(`**/api/v1/jobs/${job.id}`, (route) => route.fulfill({ json: jacked }));
      await page.reload();
      await page.locator('#loop-card').waitFor({ state: 'visible', timeout: 20000 });
      const jackRow = await page.locator('#loop-candidates tbody tr.selected').innerText();
      assert(jackRow.includes('jack loading') && jackRow.includes('as declared') && jackRow.includes('of it'),
        `a discrete candidate's row reads: ${jackRow}`);
      const jackEffect = await page.locator('#loop-effect').innerText();
      assert(jackEffect.includes('With jack loading (the alternative whole)'), `a discrete effect added reads: ${jackEffect}`);
      await page.unroute(`**/api/v1/jobs/${job.id}`);
    } finally {
      loop.child.kill('SIGTERM');
    }
  });

  await check('no script errors and no failed requests on the pages', async () => {
    assert(pageErrors.length === 0, pageErrors.join('\n'));
  });
} catch (error) {
  failed += 1;
  console.log(`FAILED: ${error.stack || error}`);
  await shot('failure', { fullPage: true }).catch(() => {});
} finally {
  await context.close();
  server.child.kill('SIGTERM');
  fs.rmSync(userDataDir, { recursive: true, force: true });
  fs.rmSync(work, { recursive: true, force: true });
}

console.log(`browser part took ${((Date.now() - started) / 1000).toFixed(1)} s; screenshots in ${args.artifacts}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
