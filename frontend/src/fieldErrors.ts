// API field errors in the user's language: from the stable `code` and its `params` when the server
// sends them, else the server's own message (with the allowed range) as before.
import type { ApiError, FieldError } from "./api";
import { getLang, isMsgKey, t, type MsgKey } from "./i18n";
import { formatDate } from "./time";

type Params = Record<string, unknown>;

const CODES: Record<string, MsgKey> = {
  required: "code_required",
  out_of_range: "code_out_of_range",
  too_short: "code_too_short",
  too_long: "code_too_long",
  invalid_type: "code_invalid_type",
  invalid_format: "code_invalid_format",
  not_one_of: "code_not_one_of",
  duplicate: "code_duplicate",
  not_ascending: "code_not_ascending",
  unknown_field: "code_unknown_field",
  method_domain: "code_method_domain",
  exclusive: "code_exclusive",
};

/** A recording the server refused: `file_…` codes (backend safespeed.analysis.parse), their params by name. */
function recordingKey(code: string): MsgKey | undefined {
  const key = `code_${code}`;
  return code.startsWith("file_") && isMsgKey(key) ? key : undefined;
}

/** A refused forecast: `forecast_…` and `provider_…` codes (backend safespeed.forecast_codes). */
function forecastKey(code: string): MsgKey | undefined {
  const key = `code_${code}`;
  return (code.startsWith("forecast_") || code.startsWith("provider_")) && isMsgKey(key) ? key : undefined;
}

const FORECAST_WHERE: [string, MsgKey][] = [["line", "fc_at_line"], ["response", "fc_at_response"], ["message", "fc_at_message"], ["point", "fc_at_point"]];
const ISO_TIME = /^\d{4}-\d{2}-\d{2}T\d{2}:\d{2}/;

/** A forecast's params in words: `{at}` (where in the file), names for the variable, format and provider
 *  kind, times in the organisation's zone, years as written. */
function forecastVars(p: Params, vars: Record<string, string>): void {
  const where = FORECAST_WHERE.find(([name]) => p[name] !== undefined && p[name] !== null);
  vars.at = where ? t(where[1], { [where[0]]: num(p[where[0]]) }) : "";
  for (const [name, prefix] of [["variable", "fc_var_"], ["format", "fc_format_"], ["kind", "fc_kind_"]] as const) {
    const v = p[name];
    const key = typeof v === "string" ? `${prefix}${v.replace(/^hourly\./, "")}` : "";
    if (isMsgKey(key)) vars[name] = t(key);
  }
  for (const [name, v] of Object.entries(p)) {
    if (typeof v === "string" && ISO_TIME.test(v) && name !== "value") vars[name] = formatDate(v);
    if (name.endsWith("_year")) vars[name] = String(v);
  }
}

function paramText(v: unknown): string {
  if (Array.isArray(v)) return v.map(paramText).join(", ");
  return num(v);
}

const MIB = 2 ** 20;

function num(v: unknown): string {
  return typeof v === "number" ? v.toLocaleString(getLang() === "ja" ? "ja-JP" : "en-GB", { maximumFractionDigits: 6 }) : String(v);
}

function rangeText(p: Params): string | null {
  const lo = p.min ?? p.ge ?? p.gt ?? p.minimum;
  const hi = p.max ?? p.le ?? p.lt ?? p.maximum;
  if (lo !== undefined && hi !== undefined) {
    // An open end is said so: "0〜20" for a value that must be above 0 would offer the 0 it refuses.
    const key = p.gt !== undefined ? (p.lt !== undefined ? "range_above_below" : "range_above_at_most") : p.lt !== undefined ? "range_at_least_below" : "range_between";
    return t(key, { min: num(lo), max: num(hi) });
  }
  if (lo !== undefined) return t(p.gt !== undefined ? "range_above" : "range_at_least", { min: num(lo) });
  if (hi !== undefined) return t(p.lt !== undefined ? "range_below" : "range_at_most", { max: num(hi) });
  return null;
}

/** The text shown under a field for one API field error. */
export function fieldErrorText(f: FieldError & { code?: string | null; params?: Params | null }): string {
  const key = f.code ? (CODES[f.code] ?? recordingKey(f.code) ?? forecastKey(f.code)) : undefined;
  if (!key) return f.allowed ? `${f.message}（${t("allowed")}: ${f.allowed}）` : f.message;
  const p = f.params ?? {};
  const vars: Record<string, string> = {};
  // Every param by its own name (sizes also in MiB); the generic codes' derived texts below take precedence.
  for (const [name, v] of Object.entries(p)) {
    vars[name] = paramText(v);
    if (name.endsWith("_bytes") && typeof v === "number") vars[`${name.slice(0, -6)}_mib`] = num(Math.ceil((v / MIB) * 10) / 10);
  }
  const range = rangeText(p);
  vars.range = range ?? "";
  const length = p.min_length ?? p.max_length ?? p.limit;
  if (length !== undefined) vars.n = num(length);
  const options = p.allowed ?? p.options ?? p.choices;
  vars.options = Array.isArray(options) ? options.join(", ") : options !== undefined ? String(options) : (f.allowed ?? "");
  const forecast = forecastKey(f.code ?? "") !== undefined;
  if (forecast) forecastVars(p, vars);
  let text = t(key, vars);
  // A forecast's text may begin with its place or not: the English sentence begins with a capital either way.
  if (forecast && getLang() === "en") text = text.charAt(0).toUpperCase() + text.slice(1);
  // A range the code did not carry comes from the older `allowed` text.
  if (f.code === "out_of_range" && !range && f.allowed) text = `${t("code_out_of_range_plain")}（${t("allowed")}: ${f.allowed}）`;
  return text.replace(/（）|\(\)/g, "").trim();
}

export function fieldErrorsOf(e: ApiError): Record<string, string> {
  const errs: Record<string, string> = {};
  for (const f of e.fieldErrors) errs[f.field] = fieldErrorText(f);
  return errs;
}

const FAILURE_KEYS: Record<ApiError["kind"], MsgKey> = {
  network: "err_network",
  server: "err_server",
  forbidden: "err_forbidden",
  not_found: "err_not_found",
  auth: "err_session",
  conflict: "err_conflict",
  invalid: "err_invalid",
  rate_limited: "err_rate_limited",
  other: "err_other",
};

/** A failed request in the user's language. The server's own `detail` is English: it is added only in
 *  English; a coded field error is added in the user's language. */
export function failureText(e: ApiError): string {
  const text = t(FAILURE_KEYS[e.kind], { status: e.status });
  if (e.kind === "network" || e.kind === "server") return text;
  const first = e.fieldErrors[0];
  const detail = first ? fieldErrorText(first) : getLang() === "en" ? e.problem?.detail : undefined;
  return detail ? `${text} (${detail})` : text;
}
