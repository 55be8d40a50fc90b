// The fitted polynomial of GET /jobs/{id}/surface as a function, so the page can redraw a grid with the
// held factor moved. It is checked against the server's own grid first: the page never draws a surface
// that disagrees with the server's.

/** "A2B" -> [["A", 2], ["B", 1]]; "1" -> []. */
export function termPowers(term) {
  if (term === '1') return [];
  const powers = [];
  for (const [, letter, power] of term.matchAll(/([A-Z])(\d*)/g)) powers.push([letter, power ? Number(power) : 1]);
  return powers;
}

/** Coded value of an actual one: low -> -1, high -> +1. */
export function toCoded(factor, actual) {
  const mid = (factor.low + factor.high) / 2;
  const half = (factor.high - factor.low) / 2;
  return (actual - mid) / half;
}

/**
 * A predictor (settings by letter, actual units -> degrees) in the given coding: the coefficients of
 * `surface.coefficients[coding]`, the factors' limits for the coding.
 */
export function predictor(surface, coding) {
  const byLetter = Object.fromEntries(surface.factors.map((f) => [f.letter, f]));
  const terms = surface.terms.map((t) => ({ powers: termPowers(t), b: surface.coefficients[coding][t].estimate }));
  return (actual) => {
    let sum = 0;
    for (const { powers, b } of terms) {
      let value = b;
      for (const [letter, power] of powers) {
        const x = coding === 'coded' ? toCoded(byLetter[letter], actual[letter]) : actual[letter];
        value *= x ** power;
      }
      sum += value;
    }
    return sum;
  };
}

/** z[i][j] at (x_values[j], y_values[i]) with the grid's held factors, from a predictor. */
export function gridValues(grid, predict, held = grid.held) {
  return grid.y_values.map((y) => grid.x_values.map((x) => predict({ ...held, [grid.x]: x, [grid.y]: y })));
}

/**
 * The predictor that reproduces the server's grids (largest difference under 1e-6 of the range), trying
 * the ANOVA's coding first; null when neither does.
 */
export function verifiedPredictor(surface) {
  const codings = surface.anova?.coding === 'actual' ? ['actual', 'coded'] : ['coded', 'actual'];
  for (const coding of codings) {
    if (!surface.coefficients?.[coding]) continue;
    const predict = predictor(surface, coding);
    let worst = 0;
    let range = 1;
    for (const grid of surface.grids) {
      const mine = gridValues(grid, predict);
      grid.z.forEach((row, i) =>
        row.forEach((z, j) => {
          if (z === null) return;
          worst = Math.max(worst, Math.abs(z - mine[i][j]));
          range = Math.max(range, Math.abs(z));
        }),
      );
    }
    if (worst <= 1e-6 * range) return { coding, predict };
  }
  return null;
}
