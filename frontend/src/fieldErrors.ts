// API field errors in the user's language: from the stable `code` and its `params` when the server
// sends them, else the server's own message (with the allowed range) as before.
import type { ApiError, FieldError } from "./api";
import { getLang, isMsgKey, t, type MsgKey } from "./i18n";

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
  const key = f.code ? (CODES[f.code] ?? recordingKey(f.code)) : undefined;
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
  let text = t(key, vars);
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
