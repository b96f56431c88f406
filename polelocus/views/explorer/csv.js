// polelocus explorer: download the poles of the current view (the shown groups at the
// current grid point, with the no-damper poles beside them) as a CSV file made in the
// browser (a Blob). filter: the BooleanFilter of the shown branches.
const keep = filter.booleans;
const d = pts.data, b = bare.data;
const rows = ["mode,group,x_l_m,c_l_N_s_per_m,re_1_s,freq_hz,gamma_1_s,zeta," +
              "bare_re_1_s,bare_freq_hz,bare_zeta"];
const fmt = (v) => Number(v).toPrecision(9);
for (let k = 0; k < d.mode.length; k++) {
  if (keep != null && !keep[k]) continue;
  rows.push([d.mode[k], d.group[k], fmt(d.x[k]), fmt(d.c[k]), fmt(d.re[k]), fmt(d.fhz[k]),
             fmt(d.gamma[k]), fmt(d.zeta[k]), fmt(b.re[k]), fmt(b.fhz[k]),
             fmt(b.zeta[k])].join(","));
}
const text = rows.join("\n") + "\n";
const a = document.createElement("a");
a.href = URL.createObjectURL(new Blob([text], {type: "text/csv"}));
a.download = `${prefix}poles_x${Number(d.x[0]).toFixed(1)}m_c${Number(d.c[0]).toFixed(0)}Nspm.csv`;
document.body.appendChild(a);
a.click();
a.remove();
setTimeout(() => URL.revokeObjectURL(a.href), 10000);
window.polelocus_last_csv = text;       // for tests and the browser console
