// Number and text formatting shared by the pages: fixed decimals as the seed paper prints its tables,
// powers of ten for the very large or small, and the paper's term notation (A2B -> A²B).

const SUPERSCRIPT = { '-': '⁻', 0: '⁰', 1: '¹', 2: '²', 3: '³', 4: '⁴', 5: '⁵', 6: '⁶', 7: '⁷', 8: '⁸', 9: '⁹' };
const superscript = (text) => [...String(text)].map((c) => SUPERSCRIPT[c] ?? c).join('');

/** A number with `digits` decimals; "–" for null; scientific (1.23×10⁹) outside 1e-3..1e6. */
export function num(value, digits = 2) {
  if (value === null || value === undefined || Number.isNaN(value)) return '–';
  if (!Number.isFinite(value)) return value > 0 ? '∞' : '−∞';
  const magnitude = Math.abs(value);
  if (magnitude !== 0 && (magnitude >= 1e6 || magnitude < 10 ** -digits / 2)) {
    const [mantissa, exponent] = value.toExponential(2).split('e');
    return `${mantissa.replace('-', '−')}×10${superscript(Number(exponent))}`;
  }
  return value.toFixed(digits).replace('-', '−');
}

/** A p-value as the paper prints it: four decimals, "<0.0001" below that. */
export function pValue(p) {
  if (p === null || p === undefined) return '–';
  return p < 1e-4 ? '<0.0001' : p.toFixed(4);
}

/** An angle in degrees with two decimals and the unit. */
export function deg(value) {
  return value === null || value === undefined ? '–' : `${num(value, 2)}°`;
}

/** A model term in the paper's notation as HTML-safe text: "A2B" -> "A²B", "1" -> "Intercept". */
export function term(name) {
  if (name === '1') return 'Intercept';
  return name.replace(/([A-Z])(\d+)/g, (_, letter, power) => letter + superscript(power));
}

/** The factor's parameter name for people: "static_friction" -> "static friction". */
export function parameterLabel(parameter) {
  return String(parameter).replaceAll('_', ' ');
}

/** "2026-12-14T01:51:22.144Z" -> a short local date and time; "–" for null. */
export function when(timestamp) {
  if (!timestamp) return '–';
  const date = new Date(timestamp);
  return date.toLocaleString(undefined, { dateStyle: 'medium', timeStyle: 'short' });
}

/** Seconds as "2.8 s", "4 min 10 s", "1 h 02 min". */
export function duration(seconds) {
  if (seconds === null || seconds === undefined) return '–';
  if (seconds < 60) return `${seconds.toFixed(1)} s`;
  if (seconds < 3600) return `${Math.floor(seconds / 60)} min ${String(Math.round(seconds % 60)).padStart(2, '0')} s`;
  return `${Math.floor(seconds / 3600)} h ${String(Math.round((seconds % 3600) / 60)).padStart(2, '0')} min`;
}

/** Creates an element: el('td', {class: 'num'}, 'text', child, ...). Strings become text nodes. */
export function el(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (value === undefined || value === null || value === false) continue;
    if (key === 'class') node.className = value;
    else if (key.startsWith('on')) node.addEventListener(key.slice(2), value);
    else node.setAttribute(key, value === true ? '' : value);
  }
  for (const child of children.flat()) {
    if (child === null || child === undefined || child === false) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

/** A state badge (queued, running, succeeded, failed, cancelled). */
export function stateBadge(state) {
  return el('span', { class: `badge state-${state}` }, state);
}

/** A progress bar with "done / total runs" beside it. */
export function progressBar(progress) {
  const fraction = Math.max(0, Math.min(1, progress.fraction ?? 0));
  const failed = progress.runs_failed ? `, ${progress.runs_failed} failed` : '';
  return el(
    'div',
    { class: 'progress', title: `${Math.round(fraction * 100)}%` },
    el('div', { class: 'progress-track' }, el('div', { class: 'progress-fill', style: `width: ${(fraction * 100).toFixed(1)}%` })),
    el('span', { class: 'progress-text' }, `${progress.runs_done} / ${progress.runs_total} runs${failed}`),
  );
}
