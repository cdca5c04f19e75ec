// The answer of POST /v1/ukc-checks drawn: the large GO / NO-GO with its margin, the stacked
// allowance bar at the limiting keel point (each term labelled, the policy's line), the
// speed-UKC curve of the speed table with the highest passing speed marked, every keel point,
// the warnings and the defaults the check used.

import { clear, el, fixed } from "./dom.js";

const POINT_WORDS = {
  bow: "bow", stern: "stern", bilge_port: "port bilge", bilge_starboard: "starboard bilge",
  least: "least",
};
const POINT_HEADS = {
  bow: "Bow", stern: "Stern", bilge_port: "Bilge P", bilge_starboard: "Bilge S", least: "Least",
};
const TERM_COLOURS = {
  squat: "#1f6fb2", wave_motion: "#0f8b8d", heel: "#d0611a", fresh_water: "#6a4c93",
  draft_uncertainty: "#8d6e63",
};
const FIXED_COLOURS = ["#5d6b7a", "#8a96a3", "#a98f4f", "#b36b84", "#4f7a5a"];
const MAX_SPEED_COLOUR = "#b8860b";
const POLICY_COLOUR = "#c62828";
/** A term is drawn when it is not zero to the millimetre. */
export const TERM_DRAWN_M = 0.0005;

let speedChart = null;
let speedObserver = null;
let barObserver = null;

export function termWords(term) {
  return term.replace(/_/g, " ");
}

export function termColour(term, index = 0) {
  return TERM_COLOURS[term] || FIXED_COLOURS[index % FIXED_COLOURS.length];
}

/** A signed length to the millimetre: "+1.574 m" / "-0.210 m". */
export function signed(value) {
  if (typeof value !== "number" || !Number.isFinite(value)) return "–";
  return `${value >= 0 ? "+" : ""}${value.toFixed(3)} m`;
}

function figure(label, value, data) {
  return el("div", { class: "figure" }, el("span", { class: "figure-label" }, label),
            el("strong", { class: "figure-value num", dataset: data }, value));
}

/** The verdict card: GO / NO-GO, the margin, the limiting point and term, the key figures. */
export function renderVerdict(node, answer) {
  clear(node);
  const go = answer.verdict === "go";
  node.classList.toggle("go", go);
  node.classList.toggle("no-go", !go);
  const where = POINT_WORDS[answer.limiting.point] || answer.limiting.point;
  const depthWords = answer.charted_depth_m != null
    ? `${fixed(answer.depth_m, 2)} m (charted ${fixed(answer.charted_depth_m, 2)} m + level `
      + `${fixed(answer.water_level_m ?? 0, 2)} m)`
    : `${fixed(answer.depth_m, 2)} m`;
  node.append(
    el("div", { class: "verdict-line" },
      el("span", { class: `big-verdict ${go ? "go" : "no-go"}`, id: "ukc-verdict",
                   dataset: { verdict: answer.verdict } }, go ? "GO" : "NO-GO"),
      el("div", { class: "margin-block" },
        el("span", { class: "figure-label" }, "margin"),
        el("strong", { class: "big-margin num", id: "ukc-margin",
                       dataset: { value: String(answer.margin_m) } }, signed(answer.margin_m)))),
    el("p", { class: "verdict-words" },
      "Least net UKC ", el("strong", { class: "num", id: "ukc-least" },
                          `${fixed(answer.least_net_ukc_m, 3)} m`),
      ` at the ${where} (limited by ${termWords(answer.limiting.term)}); required `,
      el("strong", { class: "num", id: "ukc-required" }, `${fixed(answer.required_net_ukc_m, 3)} m`),
      ` — ${answer.policy}.`),
    el("div", { class: "figures" },
      figure("max speed", answer.max_speed_kn == null ? "none passes"
        : `${fixed(answer.max_speed_kn, 1)} kn`, { ukc: "max-speed" }),
      figure("max draft", answer.max_draft_m == null ? "none passes"
        : `${fixed(answer.max_draft_m, 2)} m`, { ukc: "max-draft" }),
      figure("speed", `${fixed(answer.speed_kn, 1)} kn`, { ukc: "speed" }),
      figure("static draft", `${fixed(answer.static_draft_m, 3)} m`, { ukc: "static-draft" }),
      figure("h/T", fixed(answer.gross_ukc_ratio, 2), { ukc: "gross-ratio" }),
      figure("depth Froude", fixed(answer.depth_froude, 3), { ukc: "fh" })),
    el("p", { class: "muted small-print" },
      `${answer.ship_name ? answer.ship_name + ", " : ""}${answer.hull_name}; drafts `
      + `${fixed(answer.draft_fwd_m, 2)} m fwd / ${fixed(answer.draft_aft_m, 2)} m aft; depth `
      + depthWords + (answer.available_depth_m !== answer.depth_m
        ? `, ${fixed(answer.available_depth_m, 2)} m to the nautical bottom` : "") + "."));
}

/** The limiting point's entry of `points`. */
export function limitingPoint(answer) {
  return answer.points.find((p) => p.name === answer.limiting.point)
    || answer.points.find((p) => p.name === "least") || answer.points[0];
}

/**
 * The stacked bar of the gross clearance at the limiting point: each non-zero allowance, then
 * what is left (the net UKC); the policy's line sits where the net UKC has to reach.
 */
export function renderAllowanceBar(node, answer) {
  clear(node);
  const point = limitingPoint(answer);
  const terms = Object.entries(point.allowances);
  const taken = terms.reduce((sum, [, v]) => sum + Math.abs(v), 0);
  const net = point.net_ukc_m;
  const required = answer.required_net_ukc_m;
  const total = Math.max(taken + Math.max(net, 0), taken + required) * 1.04 || 1;
  const share = (value) => `${((100 * Math.abs(value)) / total).toFixed(2)}%`;
  const bar = el("div", { class: "stack", role: "img", "aria-label":
    `at the ${POINT_WORDS[point.name]}: allowances ${fixed(taken, 3)} m, net UKC `
    + `${fixed(net, 3)} m against ${fixed(required, 3)} m required` });
  let fixedIndex = 0;
  const colours = {};
  for (const [term, value] of terms) {
    colours[term] = termColour(term, TERM_COLOURS[term] ? 0 : fixedIndex++);
    if (Math.abs(value) < TERM_DRAWN_M) continue;
    const segment = el("div", { class: `segment${value < 0 ? " gain" : ""}`,
                                dataset: { term, value: String(value) },
                                title: `${termWords(term)} ${fixed(value, 3)} m` },
                       el("span", { class: "segment-label" },
                          `${termWords(term)} ${fixed(value, 2)}`));
    segment.style.width = share(value);
    segment.style.background = colours[term];
    bar.append(segment);
  }
  if (net > 0) {
    const rest = el("div", { class: `segment net ${net >= required ? "go" : "no-go"}`,
                             dataset: { net: String(net) }, title: `net UKC ${fixed(net, 3)} m` },
                    el("span", { class: "segment-label" }, `net UKC ${fixed(net, 2)}`));
    rest.style.width = share(net);
    bar.append(rest);
  }
  const line = el("div", { class: "policy-line", title: `required net UKC ${fixed(required, 3)} m`,
                           dataset: { required: String(required) } });
  line.style.left = `${((100 * (taken + required)) / total).toFixed(2)}%`;
  bar.append(line);
  // The bottom (the gross clearance from the keel): inside the allowances when they overrun it.
  const gross = Math.max(taken + net, 0);
  const bottom = el("div", { class: `bottom-line${net < 0 ? " overrun" : ""}${
    gross < 0.5 * total ? " label-right" : ""}`,
                             title: `the bottom: gross clearance ${fixed(taken + net, 3)} m` },
                    el("span", {}, net < 0 ? `bottom (short ${fixed(-net, 2)} m)` : "bottom"));
  bottom.style.left = `${((100 * gross) / total).toFixed(2)}%`;
  bar.append(bottom);

  const legend = el("tbody");
  for (const [term, value] of terms) {
    const about = answer.allowances[term];
    const swatch = el("span", { class: "swatch" });
    swatch.style.background = colours[term];
    legend.append(el("tr", { class: Math.abs(value) < TERM_DRAWN_M ? "muted" : "",
                             dataset: { legendTerm: term } },
      el("th", { scope: "row" }, swatch, termWords(term)),
      el("td", { class: "num" }, fixed(value, 3)),
      el("td", { class: "about" }, about ? `${about.method}` : "",
         about && about.source ? el("span", { class: "source" }, about.source) : null)));
  }
  legend.append(el("tr", { class: "net-row" },
    el("th", { scope: "row" }, el("span", { class: `swatch net ${net >= required ? "go" : "no-go"}` }),
       "net UKC"),
    el("td", { class: "num" }, fixed(net, 3)),
    el("td", { class: "about" }, (net >= 0 ? "left under the keel"
      : `the allowances reach ${fixed(-net, 3)} m below the bottom`)
      + `; the policy asks ${fixed(required, 3)} m (dashed line)`)));
  const labels = el("div", { class: "stack-labels" });
  node.append(
    el("p", { class: "muted small-print" }, `At the ${POINT_WORDS[point.name]}: keel `
       + `${fixed(point.static_keel_depth_m, 2)} m below the water, gross clearance `
       + `${fixed(taken + net, 3)} m, left to right from the keel to the bottom.`),
    bar,
    el("div", { class: "stack-scale" }, el("span", {}, "keel")),
    labels,
    el("div", { class: "table-wrap" }, el("table", { class: "legend" },
      el("thead", {}, el("tr", {}, el("th", { scope: "col" }, "term"),
                         el("th", { scope: "col", class: "num" }, "m"),
                         el("th", { scope: "col" }, "method and source"))),
      legend)));
  placeLabels(bar, labels);
  if (barObserver) barObserver.disconnect();
  let width = bar.clientWidth;
  barObserver = new ResizeObserver(() => {
    if (bar.clientWidth !== width) {
      width = bar.clientWidth;
      placeLabels(bar, labels);
    }
  });
  barObserver.observe(bar);
}

/**
 * Each segment's label inside it when it fits, else under the bar (centred under its segment,
 * on as many lines as the labels need not to overlap), with the segment's colour.
 */
function placeLabels(bar, box) {
  clear(box);
  const barBox = bar.getBoundingClientRect();
  if (!barBox.width) return;
  const rows = []; // the right edge of the last label on each line, px
  for (const segment of bar.querySelectorAll(".segment")) {
    const inner = segment.querySelector(".segment-label");
    inner.hidden = false;
    if (inner.scrollWidth <= segment.clientWidth - 2) continue;
    inner.hidden = true;
    const swatch = el("span", { class: "swatch" });
    swatch.style.background = segment.style.background;
    if (segment.classList.contains("net")) {
      swatch.classList.add("net", segment.classList.contains("go") ? "go" : "no-go");
    }
    const label = el("span", { class: "stack-label",
                               dataset: { labelFor: segment.dataset.term || "net" } },
                     swatch, inner.textContent);
    box.append(label);
    const width = label.offsetWidth;
    const box_ = segment.getBoundingClientRect();
    let x = box_.left - barBox.left + box_.width / 2 - width / 2;
    x = Math.max(0, Math.min(x, barBox.width - width));
    let row = rows.findIndex((right) => right + 8 <= x);
    if (row < 0) {
      row = rows.length;
      rows.push(0);
    }
    rows[row] = x + width;
    label.style.left = `${x.toFixed(1)}px`;
    label.style.top = `${(row * 1.3).toFixed(2)}rem`;
  }
  box.style.height = `${(rows.length * 1.3).toFixed(2)}rem`;
}

/** Terms as rows, keel points as columns, the net UKC last. */
export function renderPoints(table, answer) {
  clear(table);
  const points = answer.points;
  const terms = [];
  for (const point of points) {
    for (const term of Object.keys(point.allowances)) if (!terms.includes(term)) terms.push(term);
  }
  const head = el("tr", {}, el("th", { scope: "col" }, "m"), points.map((p) => el(
    "th", { scope: "col", class: `num${p.name === answer.limiting.point ? " limiting" : ""}` },
    POINT_HEADS[p.name] || p.name)));
  const body = el("tbody");
  body.append(el("tr", { class: "muted" }, el("th", { scope: "row" }, "keel depth"),
    points.map((p) => el("td", { class: "num" }, fixed(p.static_keel_depth_m, 2)))));
  for (const term of terms) {
    body.append(el("tr", {}, el("th", { scope: "row" }, termWords(term)),
      points.map((p) => el("td", { class: "num" }, fixed(p.allowances[term], 3)))));
  }
  body.append(el("tr", { class: "net-row" }, el("th", { scope: "row" }, "net UKC"),
    points.map((p) => el("td", { class: `num${p.name === answer.limiting.point ? " limiting" : ""}`,
                                 dataset: { pointNet: p.name } }, fixed(p.net_ukc_m, 3)))));
  table.append(el("thead", {}, head), body);
}

/** The speed table with the highest passing speed marked (its own row when beyond the table). */
export function renderSpeedTable(table, answer) {
  clear(table);
  const rows = [...answer.speed_table];
  const best = answer.max_speed_kn;
  const body = el("tbody");
  let marked = false;
  const markRow = (speed) => el("tr", { class: "max-speed", dataset: { maxSpeed: String(speed) } },
    el("td", { class: "num" }, `${fixed(speed, 1)} kn`),
    el("td", { colspan: 2 }, el("strong", {}, "highest passing speed")));
  for (const row of rows) {
    if (best != null && !marked && best < row.speed_kn - 1e-9) {
      body.append(markRow(best));
      marked = true;
    }
    const here = best != null && Math.abs(row.speed_kn - best) < 1e-9;
    const tr = el("tr", { class: here ? "max-speed" : "", dataset: here
      ? { maxSpeed: String(best), speed: String(row.speed_kn) } : { speed: String(row.speed_kn) } },
      el("td", { class: "num" }, `${fixed(row.speed_kn, 1)} kn`),
      el("td", { class: "num" }, row.net_ukc_m == null ? "aground" : `${fixed(row.net_ukc_m, 3)} m`),
      el("td", {}, el("span", { class: `tag ${row.verdict === "go" ? "ok" : "failed"}` },
                     row.verdict === "go" ? "go" : "no-go"),
         here ? el("strong", {}, " highest passing speed") : null));
    if (here) marked = true;
    body.append(tr);
  }
  if (best != null && !marked) body.append(markRow(best));
  if (best == null) {
    body.append(el("tr", { class: "max-speed" }, el("td", { colspan: 3 },
      el("strong", { class: "fail-text" }, "no speed passes, not even at rest"))));
  }
  table.append(el("thead", {}, el("tr", {}, el("th", { scope: "col", class: "num" }, "speed"),
    el("th", { scope: "col", class: "num" }, "net UKC"), el("th", { scope: "col" }, "verdict"))),
  body);
}

function drawSpeedMarks(u, answer) {
  const ctx = u.ctx;
  const ratio = window.devicePixelRatio || 1;
  const { left, top, width, height } = u.bbox;
  ctx.save();
  ctx.textBaseline = "alphabetic";
  ctx.font = `${11 * ratio}px system-ui, sans-serif`;
  const required = answer.required_net_ukc_m;
  const y = u.valToPos(required, "y", true);
  if (y >= top && y <= top + height) {
    ctx.strokeStyle = POLICY_COLOUR;
    ctx.lineWidth = 1.5 * ratio;
    ctx.setLineDash([6 * ratio, 4 * ratio]);
    ctx.beginPath();
    ctx.moveTo(left, y);
    ctx.lineTo(left + width, y);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = POLICY_COLOUR;
    ctx.textAlign = "left";
    ctx.fillText(`required ${fixed(required, 2)} m`, left + 4 * ratio, y - 4 * ratio);
  }
  const best = answer.max_speed_kn;
  if (best != null) {
    const x = u.valToPos(best, "x", true);
    ctx.strokeStyle = MAX_SPEED_COLOUR;
    ctx.fillStyle = MAX_SPEED_COLOUR;
    ctx.lineWidth = 3 * ratio;
    ctx.beginPath();
    ctx.moveTo(x, top);
    ctx.lineTo(x, top + height);
    ctx.stroke();
    const label = `max ${fixed(best, 1)} kn`;
    ctx.textAlign = "left";
    ctx.font = `bold ${12 * ratio}px system-ui, sans-serif`;
    const textWidth = ctx.measureText(label).width;
    const tx = x + 5 * ratio + textWidth > left + width ? x - 5 * ratio - textWidth : x + 5 * ratio;
    ctx.fillText(label, tx, top + 14 * ratio);
  }
  ctx.restore();
}

export function destroySpeedChart() {
  if (speedChart) speedChart.destroy();
  speedChart = null;
  if (speedObserver) speedObserver.disconnect();
  speedObserver = null;
}

/** The speed-UKC curve (uPlot) with the policy's line and the highest passing speed. */
export function drawSpeedChart(holder, answer) {
  destroySpeedChart();
  clear(holder);
  const rows = answer.speed_table.filter((r) => typeof r.net_ukc_m === "number");
  holder.dataset.maxSpeedKn = answer.max_speed_kn == null ? "" : String(answer.max_speed_kn);
  if (!rows.length) {
    holder.append(el("p", { class: "muted" }, "No speed table in this answer."));
    return;
  }
  const xs = rows.map((r) => r.speed_kn);
  const ys = rows.map((r) => r.net_ukc_m);
  const xMax = Math.max(xs[xs.length - 1], answer.max_speed_kn ?? 0) + 0.5;
  const values = [...ys, answer.required_net_ukc_m];
  const options = {
    width: holder.clientWidth || 400, height: 220,
    scales: {
      x: { time: false, range: () => [Math.max(0, xs[0] - 0.5), xMax] },
      y: { range: () => {
        const lo = Math.min(...values, 0);
        const hi = Math.max(...values);
        return [lo, hi + 0.15 * (hi - lo || 1)];
      } },
    },
    axes: [{ label: "speed (kn)", labelSize: 20, size: 34 },
           { label: "net UKC (m)", labelSize: 18, size: 50 }],
    series: [{ label: "speed (kn)", value: (u, v) => (v == null ? "–" : fixed(v, 1)) },
             { label: "net UKC (m)", stroke: "#1f6fb2", width: 2,
               points: { show: true, size: 6, fill: "#1f6fb2" },
               value: (u, v) => (v == null ? "–" : fixed(v, 3)) }],
    legend: { show: false },
    cursor: { drag: { x: false, y: false } },
    hooks: { draw: [(u) => drawSpeedMarks(u, answer)] },
  };
  speedChart = new uPlot(options, [xs, ys], holder);
  if (answer.max_speed_kn != null && answer.max_speed_kn > xs[xs.length - 1]) {
    holder.append(el("p", { class: "hint" }, `The table runs from ${fixed(xs[0], 0)} kn to the `
      + `speed checked; the highest passing speed (${fixed(answer.max_speed_kn, 1)} kn, the `
      + "bold line) was searched beyond it."));
  }
  speedObserver = new ResizeObserver(() => {
    const width = holder.clientWidth;
    if (speedChart && width && Math.abs(width - speedChart.width) > 1) {
      speedChart.setSize({ width, height: 220 });
    }
  });
  speedObserver.observe(holder);
}

function listCard(node, title, items, sentence) {
  clear(node);
  node.hidden = !items.length;
  if (!items.length) return;
  node.append(el("h2", {}, title), el("ul", {}, items.map((text) => el("li", {}, sentence
    ? text.charAt(0).toUpperCase() + text.slice(1) + (/[.!?)]$/.test(text) ? "" : ".")
    : text))));
}

export function renderUkcWarnings(node, warnings) {
  listCard(node, "Warnings", warnings || [], true);
}

/** The defaults the check used, as the API words them (each starts with its field's path). */
export function renderDefaults(node, defaults) {
  listCard(node, "Defaults used", defaults || [], false);
}
