// Transit / tidal window: the route as points along the chainage (charted depth, speed,
// channel), the tide as harmonic constituents, the departures to try (from, to, step) →
// POST /v1/transits → which departures pass over time (the open intervals, the latest safe
// departure) and the UKC along the route for the window's best departure, drawn here (uPlot)
// and by the service (GET /v1/transits/{id}/plot.png, fetched with the key).

import { answerOf, api, ApiError } from "./api.js";
import { clear, el, fixed } from "./dom.js";
import { clearErrors, number } from "./form.js";

/** The contract's example transit (app/schemas/transit.py TRANSIT_EXAMPLE; a test keeps them equal). */
export const TRANSIT_SAMPLE = {
  ship: { name: "Panamax box ship", hull: { library: "gourlay_containership" },
          speed_kn: 10.0, draft_fwd_m: 12.0, draft_aft_m: 12.2 },
  route: { points: [
    { name: "Fairway buoy", chainage_m: 0.0, charted_depth_m: 14.0 },
    { name: "Bar", chainage_m: 4000.0, charted_depth_m: 12.6, speed_kn: 8.0 },
    { name: "Inner channel", chainage_m: 9000.0, charted_depth_m: 13.1,
      channel: { kind: "dredged", width_m: 250.0, outer_depth_m: 8.0 } },
    { name: "Berth", chainage_m: 15000.0, charted_depth_m: 14.5 }] },
  water_level: { constituents: [{ name: "M2", amplitude_m: 1.6, phase_deg: 40.0 },
                                { name: "S2", amplitude_m: 0.5, phase_deg: 80.0 }],
                 mean_level_m: 2.0, latitude_deg: 51.0 },
  policy: { net_ukc_m: 0.5, net_ukc_percent_of_draft: 10.0 },
  window: { from: "2026-12-26T00:00:00Z", to: "2026-12-27T00:00:00Z", step_s: 600 },
};

const $ = (id) => document.getElementById(id);
const GO = "#1a7f37";
const NO_GO = "#c62828";
const LATEST = "#b8860b";

const charts = [];
let observer = null;
let plotUrl = null;
let runs = 0;

// ------------------------------------------------------------------------------ the form

function input(attributes) {
  return el("input", { type: "number", step: "any", inputmode: "decimal", ...attributes });
}

function numberOrNull(node) {
  return number(node);
}

function setValue(node, value) {
  node.value = value === undefined || value === null ? "" : String(value);
}

/** Renumber the rows' data-field paths (route.points[i]...) after an add or a removal. */
function renumber(container, path) {
  [...container.children].forEach((row, index) => {
    row.querySelector("legend").textContent = `${row.dataset.kind === "point" ? "Point"
      : "Constituent"} ${index + 1}`;
    for (const node of row.querySelectorAll("[data-part]")) {
      node.dataset.field = `${path}[${index}]${node.dataset.part === "" ? "" : "."
        + node.dataset.part}`;
      node.id = `${container.id}-${index}-${node.dataset.part.replace(/\./g, "-")}`;
    }
    row.dataset.field = `${path}[${index}]`;
  });
}

function removeButton(container, path) {
  return el("button", { type: "button", class: "small remove", "aria-label": "Remove",
                        onclick: (event) => {
                          if (container.children.length <= 1) return;
                          event.currentTarget.closest(".entry").remove();
                          renumber(container, path);
                        } }, "Remove");
}

function showChannelParts(row) {
  const kind = row.querySelector('[data-part="channel.kind"]').value;
  for (const node of row.querySelectorAll(".channel-part")) node.hidden = kind === "open";
  for (const node of row.querySelectorAll(".dredged-part")) node.hidden = kind !== "dredged";
}

function addPoint(point = {}) {
  const container = $("tr-route-rows");
  const kind = el("select", { "data-part": "channel.kind" },
    el("option", { value: "open" }, "open"), el("option", { value: "canal" }, "canal"),
    el("option", { value: "dredged" }, "dredged"));
  const row = el("fieldset", { class: "entry", dataset: { kind: "point" } }, el("legend"),
    el("div", { class: "row" },
      el("label", { class: "wide" }, "Name", el("input", { type: "text", "data-part": "name",
                                                           maxlength: 200 })),
      el("label", {}, "Chainage (m)", input({ "data-part": "chainage_m" })),
      el("label", {}, "Charted depth (m)", input({ "data-part": "charted_depth_m" })),
      el("label", {}, "Speed (kn)", input({ "data-part": "speed_kn", placeholder: "ship's" })),
      el("label", {}, "Channel", kind),
      el("label", { class: "channel-part" }, "Width (m)", input({ "data-part": "channel.width_m" })),
      el("label", { class: "channel-part dredged-part" }, "Depth beside (m)",
         input({ "data-part": "channel.outer_depth_m" }))),
    removeButton(container, "route.points"));
  const part = (name) => row.querySelector(`[data-part="${name}"]`);
  setValue(part("name"), point.name);
  for (const name of ["chainage_m", "charted_depth_m", "speed_kn"]) setValue(part(name), point[name]);
  const channel = point.channel || { kind: "open" };
  kind.value = channel.kind;
  setValue(part("channel.width_m"), channel.width_m);
  setValue(part("channel.outer_depth_m"), channel.outer_depth_m);
  kind.addEventListener("change", () => showChannelParts(row));
  container.append(row);
  showChannelParts(row);
  renumber(container, "route.points");
}

function addConstituent(item = {}) {
  const container = $("tr-constituent-rows");
  const row = el("fieldset", { class: "entry", dataset: { kind: "constituent" } }, el("legend"),
    el("div", { class: "row" },
      el("label", {}, "Name", el("input", { type: "text", "data-part": "name", maxlength: 8 })),
      el("label", {}, "Amplitude (m)", input({ "data-part": "amplitude_m" })),
      el("label", {}, "Phase (°)", input({ "data-part": "phase_deg" }))),
    removeButton(container, "water_level.constituents"));
  row.querySelector('[data-part="name"]').value = item.name || "";
  setValue(row.querySelector('[data-part="amplitude_m"]'), item.amplitude_m);
  setValue(row.querySelector('[data-part="phase_deg"]'), item.phase_deg);
  container.append(row);
  renumber(container, "water_level.constituents");
}

/** "2026-12-26T00:00:00Z" → "2026-12-26T00:00" (a datetime-local input, read as UTC). */
function localValue(iso) {
  return iso ? iso.replace(/:00(\.0+)?Z$/, "").replace(/Z$/, "").slice(0, 16) : "";
}

function isoValue(node) {
  const text = node.value.trim();
  return text ? `${text.length === 16 ? text + ":00" : text}Z` : null;
}

export function fillTransitForm(body = TRANSIT_SAMPLE) {
  $("tr-ship-name").value = body.ship.name || "";
  $("tr-ship-library").value = body.ship.hull.library;
  for (const name of ["speed_kn", "draft_fwd_m", "draft_aft_m"]) {
    setValue($(`tr-ship-${name}`), body.ship[name]);
  }
  clear($("tr-route-rows"));
  for (const point of body.route.points) addPoint(point);
  clear($("tr-constituent-rows"));
  for (const item of body.water_level.constituents || []) addConstituent(item);
  setValue($("tr-tide-mean_level_m"), body.water_level.mean_level_m);
  setValue($("tr-tide-latitude_deg"), body.water_level.latitude_deg);
  $("tr-window-from").value = localValue(body.window.from);
  $("tr-window-to").value = localValue(body.window.to);
  setValue($("tr-window-step"), body.window.step_s / 60);
  setValue($("tr-policy-net_ukc_m"), body.policy.net_ukc_m);
  setValue($("tr-policy-net_ukc_percent_of_draft"), body.policy.net_ukc_percent_of_draft);
}

/** The body of POST /v1/transits that the form describes. */
export function transitRequest() {
  const ship = { hull: { library: $("tr-ship-library").value },
                 speed_kn: numberOrNull($("tr-ship-speed_kn")) };
  const name = $("tr-ship-name").value.trim();
  for (const field of ["draft_fwd_m", "draft_aft_m"]) {
    const value = numberOrNull($(`tr-ship-${field}`));
    if (value !== null) ship[field] = value;
  }
  const points = [...$("tr-route-rows").children].map((row) => {
    const part = (n) => row.querySelector(`[data-part="${n}"]`);
    const point = {};
    const pointName = part("name").value.trim();
    if (pointName) point.name = pointName;
    point.chainage_m = numberOrNull(part("chainage_m"));
    point.charted_depth_m = numberOrNull(part("charted_depth_m"));
    const speed = numberOrNull(part("speed_kn"));
    if (speed !== null) point.speed_kn = speed;
    const kind = part("channel.kind").value;
    if (kind !== "open") {
      point.channel = { kind, width_m: numberOrNull(part("channel.width_m")) };
      if (kind === "dredged") point.channel.outer_depth_m = numberOrNull(part("channel.outer_depth_m"));
    }
    return point;
  });
  const constituents = [...$("tr-constituent-rows").children].map((row) => ({
    name: row.querySelector('[data-part="name"]').value.trim(),
    amplitude_m: numberOrNull(row.querySelector('[data-part="amplitude_m"]')),
    phase_deg: numberOrNull(row.querySelector('[data-part="phase_deg"]')),
  }));
  const waterLevel = { constituents };
  for (const [field, id] of [["mean_level_m", "tr-tide-mean_level_m"],
                             ["latitude_deg", "tr-tide-latitude_deg"]]) {
    const value = numberOrNull($(id));
    if (value !== null) waterLevel[field] = value;
  }
  const step = numberOrNull($("tr-window-step"));
  const policy = {};
  for (const field of ["net_ukc_m", "net_ukc_percent_of_draft"]) {
    const value = numberOrNull($(`tr-policy-${field}`));
    if (value !== null) policy[field] = value;
  }
  return {
    ship: name ? { name, ...ship } : ship,
    route: { points },
    water_level: waterLevel,
    policy,
    window: { from: isoValue($("tr-window-from")), to: isoValue($("tr-window-to")),
              step_s: typeof step === "number" ? step * 60 : step },
  };
}

export function wireTransitForm() {
  $("tr-add-point").addEventListener("click", () => {
    const rows = $("tr-route-rows").children;
    const last = rows.length ? Number(rows[rows.length - 1].querySelector(
      '[data-part="chainage_m"]').value) : NaN;
    addPoint(Number.isFinite(last) ? { chainage_m: last + 1000 } : {});
  });
  $("tr-add-constituent").addEventListener("click", () => addConstituent());
  $("tr-sample").addEventListener("click", () => {
    clearErrors($("transit-form"), $("tr-form-error"));
    fillTransitForm();
  });
  fillTransitForm();
}

// ------------------------------------------------------------------------------ the answer

/** "2026-12-26T05:40:00Z" → "2026-12-26 05:40 UTC". */
export function utc(iso) {
  if (!iso) return "–";
  const date = new Date(iso);
  if (Number.isNaN(date.getTime())) return iso;
  return `${date.toISOString().slice(0, 16).replace("T", " ")} UTC`;
}

function hhmm(iso) {
  const date = new Date(iso);
  return Number.isNaN(date.getTime()) ? "–" : date.toISOString().slice(11, 16);
}

function destroyCharts() {
  while (charts.length) charts.pop().destroy();
  if (observer) observer.disconnect();
  observer = null;
}

function utcDate(ts) {
  return uPlot.tzDate(new Date(ts * 1000), "Etc/UTC");
}

/** Tick labels of the departure axis: "HH:MM" in UTC, the date under midnight. */
function utcTicks(u, splits) {
  return splits.map((ts) => {
    const iso = new Date(ts * 1000).toISOString();
    const time = iso.slice(11, 16);
    return time === "00:00" ? `${time}\n${iso.slice(5, 10)}` : time;
  });
}

function renderSummary(node, answer) {
  clear(node);
  const window_ = answer.window;
  const passing = window_ ? window_.departures.filter((d) => d.verdict === "go").length : 0;
  const any = window_ && window_.latest_departure;
  const last = window_ && window_.departures.length
    ? window_.departures[window_.departures.length - 1].time : null;
  const atEnd = Boolean(any && last && Date.parse(last) === Date.parse(window_.latest_departure));
  node.classList.toggle("go", Boolean(any));
  node.classList.toggle("no-go", !any);
  node.append(
    el("div", { class: "verdict-line" },
      el("span", { class: `big-verdict ${any ? "go" : "no-go"}`, id: "tr-verdict",
                   dataset: { verdict: any ? "go" : "no_go" } }, any ? "WINDOW" : "NO WINDOW"),
      el("div", { class: "margin-block" },
        el("span", { class: "figure-label" }, "latest safe departure"),
        el("strong", { class: "big-margin num", id: "tr-latest",
                       dataset: { value: window_?.latest_departure || "" } },
           any ? utc(window_.latest_departure) : "none"))),
    el("p", { class: "verdict-words" },
      `${passing} of ${window_ ? window_.departures.length : 0} departures pass (every `
      + `${fixed((window_?.step_s || 0) / 60, 0)} min)`,
      any ? `; earliest ${utc(window_.earliest_departure)}.` : "."),
    atEnd ? el("p", { class: "hint", id: "tr-latest-note" }, "The latest safe departure is "
      + "the last one tried: the window may stay open later (try a later range).") : null,
    el("p", { class: "muted small-print" }, `${answer.ship_name ? answer.ship_name + ": " : ""}`
      + `${fixed(answer.route_length_m / 1000, 1)} km in ${fixed(answer.passage_s / 60, 0)} min; `
      + `required net UKC ${fixed(answer.required_net_ukc_m, 3)} m — ${answer.policy}.`));
}

function renderOpen(table, window_) {
  clear(table);
  const body = el("tbody");
  for (const interval of window_.open) {
    body.append(el("tr", { class: "open-interval" },
      el("td", {}, utc(interval.from)), el("td", {}, utc(interval.to))));
  }
  if (!window_.open.length) {
    body.append(el("tr", {}, el("td", { colspan: 2, class: "fail-text" },
                                "No departure in the range passes.")));
  }
  table.append(el("thead", {}, el("tr", {}, el("th", { scope: "col" }, "open from"),
                                  el("th", { scope: "col" }, "to"))), body);
}

function renderPoints(table, departure) {
  clear(table);
  const body = el("tbody");
  for (const point of departure.points) {
    body.append(el("tr", { dataset: { index: String(point.index) },
                           class: point.index === departure.limiting.index ? "limiting" : "" },
      el("td", {}, point.name || `#${point.index + 1}`),
      el("td", { class: "num" }, fixed(point.chainage_m / 1000, 1)),
      el("td", { class: "num wide-only" }, hhmm(point.time)),
      el("td", { class: "num wide-only" }, fixed(point.water_level_m, 2)),
      el("td", { class: "num" }, fixed(point.net_ukc_m, 2)),
      el("td", { class: "num" }, fixed(point.margin_m, 2)),
      el("td", {}, el("span", { class: `tag ${point.verdict === "go" ? "ok" : "failed"}` },
                     point.verdict === "go" ? "go" : "no-go"))));
  }
  table.append(el("thead", {}, el("tr", {},
    el("th", { scope: "col" }, "point"), el("th", { scope: "col", class: "num" }, "km"),
    el("th", { scope: "col", class: "num wide-only" }, "time"),
    el("th", { scope: "col", class: "num wide-only" }, "level"),
    el("th", { scope: "col", class: "num" }, "net UKC"),
    el("th", { scope: "col", class: "num" }, "margin"), el("th", { scope: "col" }, ""))), body);
}

function windowMarks(u, window_) {
  const ctx = u.ctx;
  const ratio = window.devicePixelRatio || 1;
  const { left, top, width, height } = u.bbox;
  ctx.save();
  ctx.textAlign = "left";
  ctx.textBaseline = "alphabetic";
  ctx.fillStyle = "rgba(26, 127, 55, 0.12)";
  for (const interval of window_.open) {
    const x0 = u.valToPos(Date.parse(interval.from) / 1000, "x", true);
    const x1 = u.valToPos(Date.parse(interval.to) / 1000, "x", true);
    ctx.fillRect(x0, top, Math.max(x1 - x0, 2 * ratio), height);
  }
  const y0 = u.valToPos(0, "y", true);
  if (y0 >= top && y0 <= top + height) {
    ctx.strokeStyle = NO_GO;
    ctx.lineWidth = 1.5 * ratio;
    ctx.setLineDash([6 * ratio, 4 * ratio]);
    ctx.beginPath();
    ctx.moveTo(left, y0);
    ctx.lineTo(left + width, y0);
    ctx.stroke();
    ctx.setLineDash([]);
  }
  for (const d of window_.departures) {
    const x = u.valToPos(Date.parse(d.time) / 1000, "x", true);
    const y = u.valToPos(d.margin_m, "y", true);
    ctx.beginPath();
    ctx.arc(x, y, 2.5 * ratio, 0, 2 * Math.PI);
    ctx.fillStyle = d.verdict === "go" ? GO : NO_GO;
    ctx.fill();
  }
  if (window_.latest_departure) {
    const x = u.valToPos(Date.parse(window_.latest_departure) / 1000, "x", true);
    ctx.strokeStyle = LATEST;
    ctx.fillStyle = LATEST;
    ctx.lineWidth = 3 * ratio;
    ctx.beginPath();
    ctx.moveTo(x, top);
    ctx.lineTo(x, top + height);
    ctx.stroke();
    ctx.font = `bold ${12 * ratio}px system-ui, sans-serif`;
    const label = `latest ${hhmm(window_.latest_departure)}`;
    const w = ctx.measureText(label).width;
    ctx.fillText(label, x + 5 * ratio + w > left + width ? x - 5 * ratio - w : x + 5 * ratio,
                 top + 14 * ratio);
  }
  ctx.restore();
}

function drawWindowChart(holder, window_) {
  clear(holder);
  const xs = window_.departures.map((d) => Date.parse(d.time) / 1000);
  const ys = window_.departures.map((d) => d.margin_m);
  const options = {
    width: holder.clientWidth || 400, height: 220, tzDate: utcDate,
    scales: { x: { time: true }, y: { range: (u, min, max) => {
      const lo = Math.min(min, 0);
      const hi = Math.max(max, 0);
      const pad = 0.1 * (hi - lo || 1);
      return [lo - pad, hi + pad];
    } } },
    axes: [{ label: "departure (UTC)", labelSize: 20, size: 40, values: utcTicks },
           { label: "margin (m)", labelSize: 18, size: 50 }],
    series: [{ label: "departure" }, { label: "margin (m)", stroke: "#1f6fb2", width: 1.5,
                                       points: { show: false } }],
    legend: { show: false },
    cursor: { drag: { x: false, y: false } },
    hooks: { draw: [(u) => windowMarks(u, window_)] },
  };
  charts.push(new uPlot(options, [xs, ys], holder));
}

function routeMarks(u, required) {
  const ctx = u.ctx;
  const ratio = window.devicePixelRatio || 1;
  const { left, top, width, height } = u.bbox;
  const y = u.valToPos(required, "y", true);
  if (y < top || y > top + height) return;
  ctx.save();
  ctx.textAlign = "left";
  ctx.textBaseline = "alphabetic";
  ctx.strokeStyle = NO_GO;
  ctx.fillStyle = NO_GO;
  ctx.lineWidth = 1.5 * ratio;
  ctx.setLineDash([6 * ratio, 4 * ratio]);
  ctx.beginPath();
  ctx.moveTo(left, y);
  ctx.lineTo(left + width, y);
  ctx.stroke();
  ctx.font = `${11 * ratio}px system-ui, sans-serif`;
  ctx.fillText(`required ${fixed(required, 2)} m`, left + 4 * ratio, y - 4 * ratio);
  ctx.restore();
}

function drawRouteChart(holder, answer) {
  clear(holder);
  const points = answer.departure.points;
  const xs = points.map((p) => p.chainage_m / 1000);
  const ys = points.map((p) => p.net_ukc_m);
  const required = answer.required_net_ukc_m;
  const options = {
    width: holder.clientWidth || 400, height: 220,
    scales: { x: { time: false }, y: { range: () => {
      const lo = Math.min(...ys, required, 0);
      const hi = Math.max(...ys, required);
      return [lo, hi + 0.15 * (hi - lo || 1)];
    } } },
    axes: [{ label: "chainage (km)", labelSize: 20, size: 34 },
           { label: "net UKC (m)", labelSize: 18, size: 50 }],
    series: [{ label: "km" }, { label: "net UKC (m)", stroke: "#1f6fb2", width: 2,
                                points: { show: true, size: 7, fill: "#1f6fb2" } }],
    legend: { show: false },
    cursor: { drag: { x: false, y: false } },
    hooks: { draw: [(u) => routeMarks(u, required)] },
  };
  charts.push(new uPlot(options, [xs, ys], holder));
}

async function showServicePlot(answer, run) {
  const image = $("tr-plot");
  image.hidden = true;
  if (plotUrl) URL.revokeObjectURL(plotUrl);
  plotUrl = null;
  try {
    const response = await api(`v1/transits/${encodeURIComponent(answer.id)}/plot.png`,
                               { raw: true });
    const blob = await response.blob();
    if (run !== runs) return;
    plotUrl = URL.createObjectURL(blob);
    image.src = plotUrl;
    image.hidden = false;
  } catch {
    image.hidden = true; // the drawn charts above say the same
  }
}

function renderWarnings(node, warnings) {
  clear(node);
  node.hidden = !warnings.length;
  if (warnings.length) node.append(el("h2", {}, "Warnings"), el("ul", {}, warnings.map(
    (text) => el("li", {}, text))));
}

export function renderTransit(answer, run) {
  destroyCharts();
  renderSummary($("tr-summary"), answer);
  if (answer.window) {
    drawWindowChart($("tr-window-chart"), answer.window);
    renderOpen($("tr-open"), answer.window);
  }
  $("tr-route-title").textContent = `UKC along the route, departing ${utc(
    answer.departure.departure)} (the window's largest margin)`;
  drawRouteChart($("tr-route-chart"), answer);
  renderPoints($("tr-points"), answer.departure);
  renderWarnings($("tr-warnings"), answer.warnings || []);
  const holders = [$("tr-window-chart"), $("tr-route-chart")];
  observer = new ResizeObserver(() => {
    charts.forEach((chart, i) => {
      const width = holders[i].clientWidth;
      if (width && Math.abs(width - chart.width) > 1) chart.setSize({ width, height: 220 });
    });
  });
  for (const holder of holders) observer.observe(holder);
  showServicePlot(answer, run);
}

/** Submit: POST /v1/transits; `refused(exc, form, errorNode)` shows a refusal. */
export async function runTransit(event, refused) {
  event.preventDefault();
  const form = $("transit-form");
  const button = $("tr-run");
  const errorNode = $("tr-form-error");
  const run = ++runs;
  clearErrors(form, errorNode);
  const body = transitRequest();
  button.disabled = true;
  button.textContent = "Computing the window…";
  $("tr-results").setAttribute("aria-busy", "true");
  try {
    const answer = await answerOf("v1/transits", body, (fraction) => {
      if (run === runs) {
        button.textContent = `Computing the window (a job: ${Math.round(100 * fraction)} %)…`;
      }
    });
    if (run !== runs) return;
    $("tr-result").classList.remove("stale");
    $("tr-stale-note").hidden = true;
    $("tr-placeholder").hidden = true;
    $("tr-result").hidden = false;
    renderTransit(answer, run);
    Object.assign($("tr-result").dataset, { run: String(run), transitId: answer.id,
                                            request: JSON.stringify(body) });
    if (window.matchMedia("(max-width: 1100px)").matches) {
      $("tr-results").scrollIntoView({ block: "start" });
    }
  } catch (exc) {
    if (!(exc instanceof ApiError)) throw exc;
    if (!$("tr-result").hidden) {
      $("tr-result").classList.add("stale");
      $("tr-stale-note").hidden = false;
    }
    refused(exc, form, errorNode);
  } finally {
    if (run === runs) {
      button.disabled = false;
      button.textContent = "Find the window";
      $("tr-results").removeAttribute("aria-busy");
    }
  }
}
