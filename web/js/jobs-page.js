// The job list: every job with its state and progress, polled so it moves without a reload.
import { getJson } from './api.js';
import { el, progressBar, stateBadge, when } from './format.js';

const POLL_MS = 2000;
const table = document.querySelector('#jobs tbody');
const status = document.querySelector('#jobs-status');
const filter = document.querySelector('#state-filter');

function row(job) {
  const link = `job.html?id=${job.id}`;
  return el(
    'tr',
    { 'data-job-id': job.id, class: 'clickable', onclick: () => (location.href = link) },
    el('td', { class: 'num' }, el('a', { href: link }, `#${job.id}`)),
    el('td', {}, el('a', { href: link }, job.name)),
    el('td', {}, job.kind),
    el('td', {}, stateBadge(job.state), job.error ? el('div', { class: 'error-text' }, job.error) : null),
    el('td', { class: 'progress-cell' }, progressBar(job.progress)),
    el('td', {}, when(job.created_at)),
    el('td', {}, when(job.finished_at)),
  );
}

async function refresh() {
  const query = new URLSearchParams({ limit: '100' });
  if (filter.value) query.set('state', filter.value);
  try {
    const list = await getJson(`/jobs?${query}`);
    const rows = list.jobs.map(row);
    table.replaceChildren(...(rows.length ? rows : [el('tr', {}, el('td', { colspan: 7, class: 'muted' }, 'No jobs yet. Submit one with “New job”.'))]));
    const shown = list.jobs.length < list.total ? `the newest ${list.jobs.length} of ${list.total} jobs` : `${list.total} job${list.total === 1 ? '' : 's'}`;
    status.textContent = `${shown} · updated ${new Date().toLocaleTimeString()}`;
    status.classList.remove('error-text');
  } catch (error) {
    status.textContent = `Cannot reach the job service: ${error.message}. Retrying…`;
    status.classList.add('error-text');
  }
}

// One request at a time: the next poll is scheduled when the last one has answered.
async function poll() {
  await refresh();
  setTimeout(poll, POLL_MS);
}

filter.addEventListener('change', refresh);
poll();
