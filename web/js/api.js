// The job service's REST API, spoken to by relative URLs so the page works wherever `ballast serve` mounts it.

/** An HTTP error; `problem` is the RFC 9457 body when the server sent one. */
export class ApiError extends Error {
  constructor(status, problem, fallback) {
    super(problem?.detail || fallback || `HTTP ${status}`);
    this.status = status;
    this.problem = problem;
  }
}

async function parse(response) {
  const type = response.headers.get('Content-Type') || '';
  if (type.includes('json')) return response.json();
  return null;
}

const TOKEN_KEY = 'ballast-token';

/**
 * fetch() with the server's token (`ballast serve --token-file`) when one is kept in this browser. A 401
 * asks for the token once, keeps it in the browser's storage and tries again; a wrong one is forgotten.
 */
export async function fetchWithToken(url, init = {}) {
  const withToken = (token) => {
    const headers = new Headers(init.headers || {});
    if (token) headers.set('Authorization', `Bearer ${token}`);
    return fetch(url, { ...init, headers });
  };
  const kept = localStorage.getItem(TOKEN_KEY);
  let response = await withToken(kept);
  if (response.status !== 401) return response;
  if (kept) localStorage.removeItem(TOKEN_KEY);
  const given = window.prompt('This ballast server needs its access token (ballast serve --token-file):');
  if (!given) return response;
  response = await withToken(given.trim());
  if (response.status !== 401) localStorage.setItem(TOKEN_KEY, given.trim());
  return response;
}

/** GET a JSON document under /api/v1; throws ApiError on a non-2xx answer. */
export async function getJson(path) {
  const response = await fetchWithToken(`/api/v1${path}`, { headers: { Accept: 'application/json' } });
  const body = await parse(response).catch(() => null);
  if (!response.ok) throw new ApiError(response.status, body, `GET ${path}: HTTP ${response.status}`);
  return body;
}

/** POST a JSON body under /api/v1; resolves to {status, body, location}; throws ApiError on a non-2xx answer. */
export async function postJson(path, data) {
  const response = await fetchWithToken(`/api/v1${path}`, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', Accept: 'application/json, application/problem+json' },
    body: JSON.stringify(data),
  });
  const body = await parse(response).catch(() => null);
  if (!response.ok) throw new ApiError(response.status, body, `POST ${path}: HTTP ${response.status}`);
  return { status: response.status, body, location: response.headers.get('Location') };
}

/** The URL of a run's heap picture (rendered on request by the server). */
export function snapshotUrl(runId, { view = 'front', t = 'final', size = '800x600', cut = null } = {}) {
  const query = new URLSearchParams({ view, t, size });
  if (cut) query.set('cut', cut);
  return `/api/v1/runs/${runId}/snapshot.png?${query}`;
}

/** The job states after which nothing changes any more. */
export const FINAL_STATES = new Set(['succeeded', 'failed', 'cancelled']);
