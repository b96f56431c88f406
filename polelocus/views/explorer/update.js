// polelocus explorer: redraw for the grid point picked by the two sliders, or for the
// groups ticked (the same callback serves both sliders and the CheckboxGroup).
// CustomJS args:
//   grid: ColumnDataSource of the whole grid, re (1/s) and fhz (Hz) as float32, flat
//         index (i * n_val + j) * n_poles + b;
//   pts: the poles at the grid point, one row per branch (the complex plane);
//   curves: {pos_odd, pos_even, val_odd, val_even}: the branches of the odd / even
//         groups against position at the current value (x, d, fhz) and against value at
//         the current position (c, d, fhz), one polyline each, NaN after every branch
//         and for the hidden groups; d = Gamma = -Re s when meta.log, else Re s;
//   pos_slider, val_slider: indices into meta.positions and meta.values;
//   groups: CheckboxGroup (0-based group indices); filter: the BooleanFilter of the
//         pole glyphs (one entry per branch);
//   spans_x, spans_c: markers of the current position and value;
//   meta: positions, values, n_poles, log, rows (branch indices of each parity).
// Only the sources that change are replaced, each once.
const P = meta.positions, V = meta.values, n = meta.n_poles, sign = meta.log ? -1 : 1;
const nP = P.length, nV = V.length;
const clamp = (v, hi) => Math.max(0, Math.min(hi, Math.round(v)));
const i = clamp(pos_slider.value, nP - 1), j = clamp(val_slider.value, nV - 1);
const RE = grid.data.re, FZ = grid.data.fhz;
const W = 2 * Math.PI;
const moved = cb_obj === pos_slider ? "position" : (cb_obj === val_slider ? "value" : "both");

const group = pts.data.group;
if (cb_obj === groups) {
  const on = new Set(groups.active.map((g) => g + 1));
  filter.booleans = Array.from(group, (g) => on.has(g));
}
const shown = filter.booleans;

if (cb_obj !== groups) {
  const re = new Float32Array(n), fz = new Float32Array(n);
  const gamma = new Float32Array(n), zeta = new Float32Array(n);
  const base = (i * nV + j) * n;
  for (let b = 0; b < n; b++) {
    re[b] = RE[base + b];
    fz[b] = FZ[base + b];
    gamma[b] = -re[b];
    const w = W * fz[b];
    zeta[b] = -re[b] / Math.sqrt(re[b] * re[b] + w * w);
  }
  pts.data = {...pts.data, re: re, fhz: fz, gamma: gamma, zeta: zeta,
              x: new Float32Array(n).fill(P[i]), c: new Float32Array(n).fill(V[j])};
}

function polyline(src, rows, count, index) {
  const m = count + 1, d = new Float32Array(rows.length * m).fill(NaN);
  const f = new Float32Array(rows.length * m).fill(NaN);
  rows.forEach((b, r) => {
    if (shown != null && !shown[b]) return;
    for (let a = 0; a < count; a++) {
      const idx = index(a) + b;
      d[r * m + a] = sign * RE[idx];
      f[r * m + a] = FZ[idx];
    }
  });
  src.data = {...src.data, d: d, fhz: f};
}
for (const kind of ["odd", "even"]) {
  const rows = meta.rows[kind];
  if (rows.length === 0) continue;
  if (moved !== "position")             // against position, at value j
    polyline(curves["pos_" + kind], rows, nP, (a) => (a * nV + j) * n);
  if (moved !== "value")                // against value, at position i
    polyline(curves["val_" + kind], rows, nV, (a) => (i * nV + a) * n);
}
if (moved !== "position") for (const s of spans_c) s.location = V[j];
if (moved !== "value") for (const s of spans_x) s.location = P[i];
