// The submit form: builds a calibration or verification request from the fields, POSTs it, and puts the
// server's problem+json errors beside the field each error's JSON pointer names.
import { ApiError, postJson } from './api.js';
import { el } from './format.js';

const form = document.querySelector('#job-form');
const summary = document.querySelector('#form-summary');
const submitButton = document.querySelector('#submit');
const submitStatus = document.querySelector('#submit-status');
const reposeText = document.querySelector('#f-repose');
const reposePreset = document.querySelector('#f-repose-preset');

const KIND_HINTS = {
  calibration: 'Design runs over the factors, a fitted surface, its optimum, then verification runs there.',
  verification: 'Repeated runs at given parameters, t test and equivalence test against the lab target.',
};

/** The fast mode of the tests (tests/data/jobs/tiny_repose.json): about 110 spheres, seconds a run. */
const TINY_REPOSE = {
  cylinder: { diameter: 0.1, height: 0.1, lift_speed: 0.1 },
  shape: 'sphere',
  grading: { sieve_sizes: [0.017, 0.022], passing_pct: [0, 100], source: 'test: one narrow band' },
  static_kinetic_energy: 0.0001,
  max_settle_time: 5,
  max_fill_time: 5,
  threads: 1,
};
const PRESETS = { paper: {}, tiny: TINY_REPOSE };

const kind = () => form.querySelector('input[name="kind"]:checked').value;

/** Shows the parts of the form the chosen kind uses. */
function showKind() {
  const k = kind();
  for (const node of form.querySelectorAll('[data-kind]')) node.hidden = node.dataset.kind !== k;
  document.querySelector('#kind-hint').textContent = KIND_HINTS[k];
}

/** Whether a field takes part in the request (not hidden by the kind, nor inside a hidden part). */
const active = (node) => !node.closest('[hidden]');

/** Sets `value` at an RFC 6901 pointer in `target`, creating objects and arrays on the way. */
function setAt(target, pointer, value) {
  const tokens = pointer.split('/').slice(1).map((t) => t.replaceAll('~1', '/').replaceAll('~0', '~'));
  let node = target;
  tokens.forEach((token, i) => {
    if (i === tokens.length - 1) {
      node[token] = value;
      return;
    }
    if (node[token] === undefined) node[token] = /^\d+$/.test(tokens[i + 1]) ? [] : {};
    node = node[token];
  });
}

/** The request body; throws {pointer, detail} for a field the browser cannot even read. */
function buildRequest() {
  const body = { kind: kind() };
  for (const input of form.querySelectorAll('[data-pointer]:is(input, select, textarea)')) {
    if (!active(input)) continue;
    const pointer = input.dataset.pointer;
    const raw = input.value.trim();
    if (input.validity?.badInput) throw { pointer, detail: 'not a number' };
    if (raw === '') continue;
    switch (input.dataset.type) {
      case 'number':
      case 'integer':
        setAt(body, pointer, Number(raw));
        break;
      case 'json': {
        let value;
        try {
          value = JSON.parse(raw);
        } catch (error) {
          throw { pointer, detail: `not valid JSON: ${error.message}` };
        }
        if (typeof value === 'object' && value !== null && !Array.isArray(value) && Object.keys(value).length === 0) break;
        setAt(body, pointer, value);
        break;
      }
      default:
        setAt(body, pointer, raw);
    }
  }
  return body;
}

function clearErrors() {
  summary.hidden = true;
  summary.replaceChildren();
  for (const node of form.querySelectorAll('.field-error')) node.remove();
  for (const node of form.querySelectorAll('.invalid')) node.classList.remove('invalid');
  for (const node of form.querySelectorAll('[aria-invalid]')) node.removeAttribute('aria-invalid');
}

/** The visible element a pointer names, or the nearest visible one that contains it; null for none. */
function targetOf(pointer) {
  let p = pointer;
  while (p) {
    const candidates = [...form.querySelectorAll('[data-pointer]')].filter((n) => n.dataset.pointer === p && active(n));
    const visible = candidates.find((n) => n.type !== 'hidden');
    if (visible) return visible;
    p = p.slice(0, p.lastIndexOf('/'));
  }
  return null;
}

/** Puts one error message beside the element (for a table row: in its last cell). */
function showError(target, detail, pointer) {
  const message = el('p', { class: 'field-error', role: 'alert', 'data-error-pointer': pointer }, detail);
  if (target.tagName === 'TR') {
    target.classList.add('invalid');
    target.querySelector('.row-errors').append(message);
    return;
  }
  if (target.matches('input, select, textarea')) {
    target.setAttribute('aria-invalid', 'true');
    const field = target.closest('.field');
    field.classList.add('invalid');
    field.append(message);
    return;
  }
  target.classList.add('invalid');
  target.append(message);
}

/** Shows a refused request: every error beside its field, the rest (and a headline) at the top. */
function showProblem(status, problem) {
  const errors = problem?.errors?.length ? problem.errors : [{ pointer: '', detail: problem?.detail || `HTTP ${status}` }];
  const unplaced = [];
  for (const error of errors) {
    const target = error.pointer ? targetOf(error.pointer) : null;
    if (target) showError(target, error.detail, error.pointer);
    else unplaced.push(error.pointer ? `${error.pointer}: ${error.detail}` : error.detail);
  }
  summary.append(el('strong', {}, `The server refused the job (${status}${problem?.title ? `: ${problem.title}` : ''}).`));
  if (unplaced.length) summary.append(el('ul', {}, unplaced.map((text) => el('li', {}, text))));
  else summary.append(' The field is marked below.');
  summary.hidden = false;
  const first = form.querySelector('[aria-invalid="true"], tr.invalid input, .invalid');
  (first || summary).scrollIntoView({ block: 'center', behavior: 'instant' });
}

async function submit(event) {
  event.preventDefault();
  clearErrors();
  let request;
  try {
    request = buildRequest();
  } catch (error) {
    const target = targetOf(error.pointer);
    showError(target, error.detail, error.pointer);
    return;
  }
  submitButton.disabled = true;
  submitStatus.textContent = 'Submitting…';
  try {
    const { body } = await postJson('/jobs', request);
    submitStatus.textContent = `Job #${body.id} queued.`;
    location.href = `job.html?id=${body.id}`;
  } catch (error) {
    submitStatus.textContent = '';
    if (error instanceof ApiError) showProblem(error.status, error.problem);
    else showProblem(0, { detail: `Cannot reach the job service: ${error.message}` });
  } finally {
    submitButton.disabled = false;
  }
}

reposePreset.addEventListener('change', () => {
  if (reposePreset.value in PRESETS) reposeText.value = JSON.stringify(PRESETS[reposePreset.value], null, 2);
});
reposeText.addEventListener('input', () => (reposePreset.value = 'custom'));
for (const radio of form.querySelectorAll('input[name="kind"]')) radio.addEventListener('change', () => { clearErrors(); showKind(); });
form.addEventListener('submit', submit);
showKind();
