// The UKC check form: the ship as loaded (a bundled hull, speed, drafts, GM, heading), the
// place (charted depth + water level, or the depth now; density; channel), the conditions
// (waves, a turn, fixed allowances) and the port's policy.  Reads itself into the body of
// POST /v1/ukc-checks; "Fill the example" puts the contract's example (UKC_CHECK_EXAMPLE of
// app/schemas/ukc.py) in.

import { el, fixed } from "./dom.js";
import { number } from "./form.js";

/** The contract's example check (app/schemas/ukc.py UKC_CHECK_EXAMPLE; a test keeps them equal). */
export const UKC_SAMPLE = {
  ship: { name: "Panamax box ship", hull: { library: "gourlay_containership" },
          speed_kn: 10.0, draft_fwd_m: 11.8, draft_aft_m: 12.0, heading_deg: 250.0, gm_m: 1.5 },
  water: { charted_depth_m: 14.2, water_level_m: 1.3, density_kg_m3: 1012.0 },
  waves: { significant_height_m: 1.0, peak_period_s: 8.0, direction_deg: 250.0 },
  heel: { turn_radius_m: 1500.0 },
  allowances_m: { survey: 0.2, siltation: 0.1 },
  policy: { net_ukc_m: 0.5, net_ukc_percent_of_draft: 10.0, rule: "max" },
};

/** The service's policy presets (solver/ukc/policy.py POLICY_PRESETS; a test keeps them equal). */
export const POLICY_PRESETS = [
  ["net_10_percent", "Net UKC 10 % of the static draft"],
  ["net_12_5_percent", "Net UKC 12.5 % of the static draft (Antwerp's approaches)"],
  ["net_15_percent_min_1_5_m", "15 % of the static draft, at least 1.5 m"],
  ["pianc_gross_1_10", "PIANC 2014 (Report 121): gross UKC h/T ≥ 1.10 (sheltered, no waves)"],
];

const SAMPLE_HULL = "gourlay_containership";
const $ = (id) => document.getElementById(id);

let hullCatalogue = [];

function optional(target, name, id) {
  const value = number($(id));
  if (value !== null) target[name] = value;
}

function setNumber(id, value) {
  $(id).value = value === undefined || value === null ? "" : String(value);
}

/** The depth given as charted + level ("charted") or as the depth now ("now"). */
export function depthMode() {
  return document.querySelector('input[name="ukc-depth-mode"]:checked').value;
}

export function showUkcOptions() {
  const mode = depthMode();
  for (const block of document.querySelectorAll("[data-depth-mode]")) {
    block.hidden = block.dataset.depthMode !== mode;
  }
  const kind = $("ukc-water-channel-kind").value;
  $("ukc-channel-extra").hidden = kind === "open";
  for (const node of document.querySelectorAll(".ukc-dredged-only")) node.hidden = kind !== "dredged";
  $("ukc-policy-custom").hidden = $("ukc-policy-preset").value !== "";
}

function describeHull() {
  const hull = hullCatalogue.find((h) => h.name === $("ukc-ship-library").value);
  const info = $("ukc-hull-info");
  if (!hull) { info.textContent = ""; return; }
  const typed = Number($("ukc-ship-scale").value);
  const scale = Number.isFinite(typed) && typed > 0 ? typed : 1;
  const h = hull.hydrostatics;
  info.title = hull.description;
  info.textContent = `Lpp ${fixed(h.lpp_m * scale, 1)} m, B ${fixed(h.beam_m * scale, 1)} m, `
    + `design T ${fixed(h.draft_m * scale, 2)} m, Cb ${fixed(h.block_coefficient, 3)}`;
}

/** Fill the hull choices (GET /v1/hulls) of the check and of the transit. */
export function setUkcHulls(hulls) {
  hullCatalogue = hulls;
  for (const id of ["ukc-ship-library", "tr-ship-library"]) {
    const select = $(id);
    const chosen = select.value || SAMPLE_HULL;
    select.replaceChildren(...hulls.map((h) => el("option", { value: h.name }, h.name)));
    if (hulls.some((h) => h.name === chosen)) select.value = chosen;
  }
  describeHull();
}

/** Put a request body (the example) into the form. */
export function fillUkcForm(body = UKC_SAMPLE) {
  const { ship, water, waves = {}, heel = {}, allowances_m: fixedTerms = {}, policy } = body;
  $("ukc-ship-name").value = ship.name || "";
  $("ukc-ship-library").value = ship.hull.library;
  setNumber("ukc-ship-scale", ship.hull.scale ?? 1);
  for (const name of ["speed_kn", "heading_deg", "draft_fwd_m", "draft_aft_m", "gm_m"]) {
    setNumber(`ukc-ship-${name}`, ship[name]);
  }
  const mode = water.depth_m != null ? "now" : "charted";
  document.querySelector(`input[name="ukc-depth-mode"][value="${mode}"]`).checked = true;
  for (const name of ["charted_depth_m", "water_level_m", "depth_m", "density_kg_m3"]) {
    setNumber(`ukc-water-${name}`, water[name]);
  }
  const channel = water.channel || { kind: "open" };
  $("ukc-water-channel-kind").value = channel.kind;
  setNumber("ukc-water-channel-width_m", channel.width_m);
  setNumber("ukc-water-channel-outer_depth_m", channel.outer_depth_m);
  for (const name of ["significant_height_m", "peak_period_s", "direction_deg"]) {
    setNumber(`ukc-waves-${name}`, waves[name]);
  }
  setNumber("ukc-heel-turn_radius_m", heel.turn_radius_m);
  setNumber("ukc-allowance-survey", fixedTerms.survey);
  setNumber("ukc-allowance-siltation", fixedTerms.siltation);
  $("ukc-policy-preset").value = policy.preset || "";
  setNumber("ukc-policy-net_ukc_m", policy.net_ukc_m);
  setNumber("ukc-policy-net_ukc_percent_of_draft", policy.net_ukc_percent_of_draft);
  $("ukc-policy-rule").value = policy.rule || "max";
  showUkcOptions();
  describeHull();
}

/** The body of POST /v1/ukc-checks that the form describes (empty optional fields left out). */
export function ukcRequest() {
  const hull = { library: $("ukc-ship-library").value };
  const scale = number($("ukc-ship-scale"));
  if (scale !== null && scale !== 1) hull.scale = scale;
  const ship = { hull, speed_kn: number($("ukc-ship-speed_kn")) };
  const name = $("ukc-ship-name").value.trim();
  if (name) ship.name = name;
  for (const field of ["draft_fwd_m", "draft_aft_m", "heading_deg", "gm_m"]) {
    optional(ship, field, `ukc-ship-${field}`);
  }
  // Reorder to the contract's reading order (name first); JSON objects carry no order anyway.
  const shipBody = name ? { name, ...ship } : ship;

  const water = {};
  if (depthMode() === "charted") {
    water.charted_depth_m = number($("ukc-water-charted_depth_m"));
    optional(water, "water_level_m", "ukc-water-water_level_m");
  } else {
    water.depth_m = number($("ukc-water-depth_m"));
  }
  optional(water, "density_kg_m3", "ukc-water-density_kg_m3");
  const kind = $("ukc-water-channel-kind").value;
  if (kind !== "open") {
    water.channel = { kind, width_m: number($("ukc-water-channel-width_m")) };
    if (kind === "dredged") {
      water.channel.outer_depth_m = number($("ukc-water-channel-outer_depth_m"));
    }
  }
  const body = { ship: shipBody, water };

  const hs = number($("ukc-waves-significant_height_m"));
  const tp = number($("ukc-waves-peak_period_s"));
  if (hs !== null || tp !== null) {
    body.waves = { significant_height_m: hs, peak_period_s: tp };
    optional(body.waves, "direction_deg", "ukc-waves-direction_deg");
  }
  const radius = number($("ukc-heel-turn_radius_m"));
  if (radius !== null) body.heel = { turn_radius_m: radius };
  const fixedTerms = {};
  optional(fixedTerms, "survey", "ukc-allowance-survey");
  optional(fixedTerms, "siltation", "ukc-allowance-siltation");
  if (Object.keys(fixedTerms).length) body.allowances_m = fixedTerms;

  const preset = $("ukc-policy-preset").value;
  if (preset) {
    body.policy = { preset };
  } else {
    body.policy = {};
    optional(body.policy, "net_ukc_m", "ukc-policy-net_ukc_m");
    optional(body.policy, "net_ukc_percent_of_draft", "ukc-policy-net_ukc_percent_of_draft");
    body.policy.rule = $("ukc-policy-rule").value;
  }
  return body;
}

export function wireUkcForm() {
  $("ukc-policy-preset").append(...POLICY_PRESETS.map(([value, words]) => el(
    "option", { value }, words)));
  for (const radio of document.querySelectorAll('input[name="ukc-depth-mode"]')) {
    radio.addEventListener("change", showUkcOptions);
  }
  $("ukc-water-channel-kind").addEventListener("change", showUkcOptions);
  $("ukc-policy-preset").addEventListener("change", showUkcOptions);
  $("ukc-ship-library").addEventListener("change", describeHull);
  $("ukc-ship-scale").addEventListener("input", describeHull);
  fillUkcForm(UKC_SAMPLE);
}
