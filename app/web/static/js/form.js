// The encounter form: two ships (library hull, stored ship or principal particulars), the
// water and channel, the encounter.  Reads itself into the body of POST /v1/encounters and
// puts the API's 422 messages next to the inputs their `field` paths name.

import { el, fixed, SHIP_LABELS } from "./dom.js";

const ROLES = ["ship", "other"];
const SAMPLE_HULL = "gourlay_containership";

let catalogue = { hulls: [], ships: [] };

export function number(input) {
  // Empty stays null, so that the API names the missing value itself.
  const text = input.value.trim();
  if (text === "") return null;
  const value = Number(text);
  return Number.isFinite(value) ? value : text;
}

function part(fieldset, name) {
  return fieldset.querySelector(`[data-part="${name}"]`);
}

/** Build the two ship fieldsets from the template, with ids and API field paths. */
export function buildShipFieldsets(container) {
  const template = document.getElementById("ship-template");
  ROLES.forEach((role, index) => {
    const fieldset = template.content.firstElementChild.cloneNode(true);
    fieldset.dataset.role = role;
    fieldset.querySelector("legend").textContent = SHIP_LABELS[index];
    const fields = {
      name: `${role}.name`, source: `${role}.hull`, library: `${role}.hull.library`,
      scale: `${role}.hull.scale`, ship_id: `${role}.hull.ship_id`,
      lpp_m: `${role}.hull.particulars.lpp_m`, beam_m: `${role}.hull.particulars.beam_m`,
      draft_m: `${role}.hull.particulars.draft_m`,
      block_coefficient: `${role}.hull.particulars.block_coefficient`,
      speed_kn: `${role}.speed_kn`,
    };
    for (const [name, field] of Object.entries(fields)) {
      const input = part(fieldset, name);
      input.id = `${role}-${name}`;
      input.dataset.field = field;
    }
    part(fieldset, "name").value = SHIP_LABELS[index];
    part(fieldset, "source").addEventListener("change", () => showSource(fieldset));
    for (const name of ["library", "scale", "ship_id"]) {
      part(fieldset, name).addEventListener("change", () => describeHull(fieldset));
    }
    container.append(fieldset);
  });
}

function showSource(fieldset) {
  const source = part(fieldset, "source").value;
  for (const block of fieldset.querySelectorAll("[data-source]")) {
    block.hidden = block.dataset.source !== source;
  }
  describeHull(fieldset);
}

function describeHull(fieldset) {
  const info = part(fieldset, "info");
  const source = part(fieldset, "source").value;
  let hydro = null;
  let text = "";
  let scale = 1;
  if (source === "library") {
    const hull = catalogue.hulls.find((h) => h.name === part(fieldset, "library").value);
    const typed = Number(part(fieldset, "scale").value);
    scale = Number.isFinite(typed) && typed > 0 ? typed : 1;
    if (hull) { hydro = hull.hydrostatics; text = hull.description; }
  } else if (source === "stored") {
    const ship = catalogue.ships.find((s) => s.id === part(fieldset, "ship_id").value);
    if (ship) { hydro = ship.hydrostatics; text = ship.description || ""; }
  }
  info.title = text;
  if (!hydro) { info.textContent = ""; return; }
  info.textContent = `Lpp ${fixed(hydro.lpp_m * scale, 1)} m, B ${fixed(hydro.beam_m * scale, 1)}`
    + ` m, T ${fixed(hydro.draft_m * scale, 2)} m, Cb ${fixed(hydro.block_coefficient, 3)}, `
    + `${Math.round(hydro.displacement_m3 * scale ** 3).toLocaleString("en")} m³`;
}

/** Fill the hull and stored-ship choices (GET /v1/hulls, GET /v1/ships). */
export function setCatalogue(hulls, ships) {
  catalogue = { hulls, ships };
  for (const fieldset of document.querySelectorAll("fieldset.ship")) {
    const library = part(fieldset, "library");
    const chosen = library.value || SAMPLE_HULL;
    library.replaceChildren(...hulls.map((h) => el("option", { value: h.name }, h.name)));
    if (hulls.some((h) => h.name === chosen)) library.value = chosen;
    const stored = part(fieldset, "ship_id");
    const previous = stored.value;
    stored.replaceChildren(...(ships.length ? ships.map((s) => el(
      "option", { value: s.id }, `${s.name} (Lpp ${fixed(s.hydrostatics.lpp_m, 1)} m, `
      + `T ${fixed(s.hydrostatics.draft_m, 2)} m)`)) : [el("option", { value: "" },
      "no stored ships")]));
    if (ships.some((s) => s.id === previous)) stored.value = previous;
    const storedOption = part(fieldset, "source").querySelector('option[value="stored"]');
    storedOption.disabled = ships.length === 0;
    showSource(fieldset);
  }
}

function hullSpec(fieldset) {
  const source = part(fieldset, "source").value;
  if (source === "library") {
    return { library: part(fieldset, "library").value, scale: number(part(fieldset, "scale")) };
  }
  if (source === "stored") return { ship_id: part(fieldset, "ship_id").value };
  const particulars = {};
  for (const name of ["lpp_m", "beam_m", "draft_m", "block_coefficient"]) {
    const value = number(part(fieldset, name));
    if (value !== null || name !== "block_coefficient") particulars[name] = value;
  }
  return { particulars };
}

function shipSpec(fieldset) {
  const spec = { hull: hullSpec(fieldset), speed_kn: number(part(fieldset, "speed_kn")) };
  const name = part(fieldset, "name").value.trim();
  if (name) spec.name = name;
  return spec;
}

function byId(id) {
  return document.getElementById(id);
}

/** The channel kind chosen: show the inputs it needs. */
export function showChannel() {
  const kind = byId("water-channel-kind").value;
  byId("channel-extra").hidden = kind === "open";
  for (const node of document.querySelectorAll(".dredged-only")) node.hidden = kind !== "dredged";
}

/** The body of POST /v1/encounters that the form describes. */
export function encounterRequest() {
  const [shipSet, otherSet] = ROLES.map((role) => document.querySelector(
    `fieldset.ship[data-role="${role}"]`));
  const kind = byId("water-channel-kind").value;
  const channel = { kind };
  if (kind !== "open") channel.width_m = number(byId("water-channel-width_m"));
  if (kind === "dredged") channel.outer_depth_m = number(byId("water-channel-outer_depth_m"));
  const water = { depth_m: number(byId("water-depth_m")), channel };
  const density = number(byId("water-density_kg_m3"));
  if (density !== null) water.density_kg_m3 = density;
  const ship = shipSpec(shipSet);
  if (kind !== "open") ship.track_offset_m = number(byId("ship-track_offset_m")) ?? 0;
  const body = {
    ship, other: shipSpec(otherSet), water,
    kind: document.querySelector('input[name="kind"]:checked').value,
    separation_m: number(byId("separation_m")),
    dynamic: byId("dynamic").checked,
  };
  const required = number(byId("required_ukc_m"));
  if (required !== null) body.required_ukc_m = required;
  return body;
}

/** The bodies of POST /v1/squat for each ship of an encounter request, alone in the water. */
export function squatRequests(encounter) {
  const offset = encounter.ship.track_offset_m ?? 0;
  const other = { ...encounter.other };
  if (encounter.water.channel.kind !== "open") {
    other.track_offset_m = offset + (Number(encounter.separation_m) || 0);
  }
  return [encounter.ship, other].map((ship) => ({ ship, water: encounter.water }));
}

export function clearErrors(form, generalNode = byId("form-error")) {
  for (const node of form.querySelectorAll(".field-error")) node.remove();
  for (const node of form.querySelectorAll("[aria-invalid]")) node.removeAttribute("aria-invalid");
  generalNode.textContent = "";
}

function visible(node) {
  return node.offsetParent !== null || node.getClientRects().length > 0;
}

/**
 * The visible input whose data-field (or one of the paths in its data-also) is `field` or,
 * failing that, its nearest parent path.
 */
function inputFor(form, field) {
  let path = field;
  while (path) {
    const match = [...form.querySelectorAll("[data-field]")].find(
      (node) => (node.dataset.field === path
                 || (node.dataset.also || "").split(" ").includes(path)) && visible(node));
    if (match) return match;
    const cut = Math.max(path.lastIndexOf("."), path.lastIndexOf("["));
    path = cut > 0 ? path.slice(0, cut) : "";
  }
  return null;
}

/**
 * Show the API's refusal (detail: [{field, reason}]) next to the fields; what names no input
 * goes above the button.  Returns the first input marked, if any.
 */
export function showErrors(form, detail, generalNode = byId("form-error")) {
  clearErrors(form, generalNode);
  const general = [];
  let first = null;
  for (const item of detail) {
    const input = item.field ? inputFor(form, item.field) : null;
    if (!input) {
      general.push(item.field ? `${item.field}: ${item.reason}` : item.reason);
      continue;
    }
    input.setAttribute("aria-invalid", "true");
    const message = el("span", { class: "field-error", role: "alert",
                                 dataset: { errorFor: input.dataset.field } }, item.reason);
    const label = input.closest("label");
    if (label) label.append(message);
    else if (input.matches("fieldset, .row")) input.append(message); // a group's own message
    else input.after(message);
    first ??= input;
  }
  generalNode.textContent = general.join("\n");
  return first;
}
