// Calls to the service's public API with the user's API key (kept in sessionStorage).
//
// Every path is relative (`v1/...`), so the page works behind a reverse proxy that serves the
// service under a prefix.  A refused key (401) calls the handler set by `onUnauthorized`.

const KEY_STORAGE = "ukc.apiKey";

let unauthorizedHandler = () => {};

export class ApiError extends Error {
  /** A non-2xx answer: `status`, and `detail` = the API's `[{field, reason, type}]`. */
  constructor(status, detail) {
    const first = Array.isArray(detail) && detail.length ? detail[0] : null;
    super(first ? `${first.field ? first.field + ": " : ""}${first.reason}` : `HTTP ${status}`);
    this.status = status;
    this.detail = Array.isArray(detail) ? detail : [];
  }
}

export function storedKey() {
  return sessionStorage.getItem(KEY_STORAGE);
}

export function storeKey(key) {
  sessionStorage.setItem(KEY_STORAGE, key);
}

export function forgetKey() {
  sessionStorage.removeItem(KEY_STORAGE);
}

export function onUnauthorized(handler) {
  unauthorizedHandler = handler;
}

async function errorDetail(response) {
  try {
    const body = await response.json();
    if (Array.isArray(body.detail)) return body.detail;
    return [{ field: "", reason: String(body.detail ?? response.statusText), type: "http" }];
  } catch {
    return [{ field: "", reason: `${response.status} ${response.statusText}`, type: "http" }];
  }
}

/**
 * Send a request; resolve with the parsed JSON (or the Response for `raw: true`).
 * Rejects with ApiError for a non-2xx answer; a 401 also calls the unauthorized handler.
 */
export async function api(path, { method = "GET", body, raw = false, query } = {}) {
  const key = storedKey();
  const headers = { Accept: "application/json" };
  if (key) headers["X-API-Key"] = key;
  if (body !== undefined) headers["Content-Type"] = "application/json";
  let url = path;
  if (query) {
    const params = new URLSearchParams();
    for (const [name, value] of Object.entries(query)) {
      if (value !== undefined && value !== null && value !== "") params.set(name, value);
    }
    const text = params.toString();
    if (text) url += "?" + text;
  }
  let response;
  try {
    response = await fetch(url, {
      method, headers, body: body === undefined ? undefined : JSON.stringify(body),
      cache: "no-store",
    });
  } catch (exc) {
    throw new ApiError(0, [{ field: "", reason: `the service cannot be reached (${exc.message})`,
                             type: "network" }]);
  }
  if (!response.ok) {
    const detail = await errorDetail(response);
    if (response.status === 401) unauthorizedHandler(detail);
    throw new ApiError(response.status, detail);
  }
  if (raw) return response;
  return response.json();
}

/** Fetch `path` with the key and hand the answer to the browser as a file download. */
export async function download(path, query, fallbackName) {
  const response = await api(path, { query, raw: true });
  const disposition = response.headers.get("Content-Disposition") || "";
  const match = /filename="?([^";]+)"?/.exec(disposition);
  const blob = await response.blob();
  const href = URL.createObjectURL(blob);
  const link = document.createElement("a");
  link.href = href;
  link.download = match ? match[1] : fallbackName;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(href), 10000);
}

const JOB_POLL_MS = 1000;

/**
 * POST a check or transit (`path`: "v1/ukc-checks" or "v1/transits") and resolve with its
 * answer: at once, or -- when the service queued it as a job (202, no `verdict`) -- by
 * polling `path/{id}` until the job is done, calling `onProgress(fraction, message)` on the
 * way.  A job that failed or was cancelled rejects with the service's 409 (an ApiError).
 * `query` goes with the POST (e.g. `{ mode: "job" }`).
 */
export async function answerOf(path, body, onProgress = () => {}, query = undefined) {
  let answer = await api(path, { method: "POST", body, query });
  while (answer.verdict === undefined && answer.id) {
    onProgress(answer.progress ?? 0, answer.message ?? "queued");
    await new Promise((resolve) => setTimeout(resolve, JOB_POLL_MS));
    answer = await api(`${path}/${encodeURIComponent(answer.id)}`);
  }
  return answer;
}
