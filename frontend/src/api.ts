import { getLang } from "./i18n";

// The one place that talks to /api/v1: cookie session, CSRF header on unsafe methods, ETags, and
// problem+json errors turned into ApiError with field details.

export interface FieldError {
  field: string;
  message: string;
  allowed?: string | null;
  /** Stable machine code (required, out_of_range, …) and its parameters, shown in the user's language. */
  code?: string | null;
  params?: Record<string, unknown> | null;
}

export interface Problem {
  type?: string;
  title?: string;
  status?: number;
  detail?: string | null;
  errors?: FieldError[];
}

export type FailureKind = "network" | "server" | "auth" | "forbidden" | "not_found" | "conflict" | "invalid" | "rate_limited" | "other";

export class ApiError extends Error {
  constructor(
    readonly kind: FailureKind,
    readonly status: number,
    readonly problem: Problem | null,
  ) {
    super(problem?.detail || problem?.title || `${kind} (${status})`);
  }

  get fieldErrors(): FieldError[] {
    return this.problem?.errors ?? [];
  }
}

function kindOf(status: number): FailureKind {
  if (status === 401) return "auth";
  if (status === 403) return "forbidden";
  if (status === 404) return "not_found";
  if (status === 409 || status === 412) return "conflict";
  if (status === 422 || status === 400) return "invalid";
  if (status === 429) return "rate_limited";
  if (status >= 500) return "server";
  return "other";
}

let csrfToken: string | null = null;

export function setCsrfToken(token: string | null): void {
  csrfToken = token;
}

// Connection state for the banner: a failed fetch marks it lost, the next answer restores it.
type Listener = (state: ConnectionState) => void;
export interface ConnectionState {
  lost: boolean;
  serverError: boolean;
  /** When the copy shown was fetched, if the answer came from the offline copies (public/sw.js). */
  keptAt?: string | null;
}
let connection: ConnectionState = { lost: false, serverError: false, keptAt: null };
const connectionListeners = new Set<Listener>();

function setConnection(next: ConnectionState): void {
  next = { keptAt: null, ...next };
  if (next.lost === connection.lost && next.serverError === connection.serverError && next.keptAt === connection.keptAt) return;
  connection = next;
  connectionListeners.forEach((f) => f(connection));
}

export function onConnection(f: Listener): () => void {
  connectionListeners.add(f);
  f(connection);
  return () => void connectionListeners.delete(f);
}

export function clearServerError(): void {
  setConnection({ ...connection, serverError: false });
}

// A 401 anywhere sends the app back to the login screen.
let onUnauthorized: () => void = () => {};
export function setUnauthorizedHandler(f: () => void): void {
  onUnauthorized = f;
}

export interface Response<T> {
  data: T;
  etag: string | null;
}

export interface RequestOptions {
  ifMatch?: string | null;
  signal?: AbortSignal;
  /** Background calls (live chart) do not raise the global server-error banner. */
  quiet?: boolean;
}

async function send(method: string, path: string, body: unknown, opts: RequestOptions, accept: string): Promise<globalThis.Response> {
  const headers: Record<string, string> = { Accept: accept, "Accept-Language": getLang() };
  if (body !== undefined) headers["Content-Type"] = "application/json";
  if (method !== "GET" && method !== "HEAD" && csrfToken) headers["X-CSRF-Token"] = csrfToken;
  if (opts.ifMatch) headers["If-Match"] = opts.ifMatch;
  let res: globalThis.Response;
  try {
    res = await fetch(`/api/v1${path}`, {
      method,
      headers,
      body: body === undefined ? undefined : JSON.stringify(body),
      credentials: "same-origin",
      signal: opts.signal,
    });
  } catch (e) {
    if (e instanceof DOMException && e.name === "AbortError") throw e;
    setConnection({ ...connection, lost: true });
    throw new ApiError("network", 0, null);
  }
  // The offline copy of an earlier answer (public/sw.js): the network is gone, the banner says since when.
  const keptAt = res.headers.get("X-Safespeed-Stored-At");
  if (keptAt) {
    setConnection({ lost: true, serverError: false, keptAt });
    return res;
  }
  // A server error raises the banner; the next foreground success takes it down.
  let serverError = connection.serverError;
  if (!opts.quiet) serverError = res.status >= 500 ? true : res.ok ? false : serverError;
  setConnection({ lost: false, serverError });
  return res;
}

async function failure(res: globalThis.Response, path: string): Promise<ApiError> {
  let problem: Problem;
  try {
    problem = (await res.json()) as Problem;
  } catch {
    problem = { status: res.status, title: res.statusText };
  }
  const kind = kindOf(res.status);
  if (kind === "auth" && path !== "/auth/login" && path !== "/me") onUnauthorized();
  return new ApiError(kind, res.status, problem);
}

export async function request<T>(method: string, path: string, body?: unknown, opts: RequestOptions = {}): Promise<Response<T>> {
  const res = await send(method, path, body, opts, "application/json, application/problem+json");
  if (!res.ok) throw await failure(res, path);
  const text = await res.text();
  return { data: (text ? JSON.parse(text) : null) as T, etag: res.headers.get("ETag") };
}

/** A file from the API (the chart PDF), with the same error handling as JSON calls. */
export async function requestBlob(path: string): Promise<Blob> {
  const res = await send("GET", path, undefined, {}, "application/pdf, application/problem+json");
  if (!res.ok) throw await failure(res, path);
  return res.blob();
}

/** A multipart form (a forecast file upload), with the CSRF header and the same error handling. */
export async function postForm<T>(path: string, form: FormData): Promise<Response<T>> {
  const headers: Record<string, string> = { Accept: "application/json, application/problem+json", "Accept-Language": getLang() };
  if (csrfToken) headers["X-CSRF-Token"] = csrfToken;
  let res: globalThis.Response;
  try {
    res = await fetch(`/api/v1${path}`, { method: "POST", headers, body: form, credentials: "same-origin" });
  } catch {
    setConnection({ ...connection, lost: true });
    throw new ApiError("network", 0, null);
  }
  setConnection({ lost: false, serverError: res.status >= 500 });
  if (!res.ok) throw await failure(res, path);
  return { data: (await res.json()) as T, etag: res.headers.get("ETag") };
}

/** A multipart upload with progress (fetch cannot report upload progress): 0..1 to onProgress. */
export function uploadForm<T>(path: string, form: FormData, onProgress: (fraction: number) => void): Promise<Response<T>> {
  return new Promise((resolve, reject) => {
    const xhr = new XMLHttpRequest();
    xhr.open("POST", `/api/v1${path}`);
    xhr.setRequestHeader("Accept", "application/json, application/problem+json");
    xhr.setRequestHeader("Accept-Language", getLang());
    if (csrfToken) xhr.setRequestHeader("X-CSRF-Token", csrfToken);
    xhr.upload.onprogress = (e) => e.lengthComputable && onProgress(e.loaded / e.total);
    xhr.onerror = () => {
      setConnection({ ...connection, lost: true });
      reject(new ApiError("network", 0, null));
    };
    xhr.onload = () => {
      setConnection({ lost: false, serverError: xhr.status >= 500 });
      let body: unknown;
      try {
        body = xhr.responseText ? JSON.parse(xhr.responseText) : null;
      } catch {
        body = { status: xhr.status, title: xhr.statusText };
      }
      if (xhr.status >= 200 && xhr.status < 300) resolve({ data: body as T, etag: null });
      else {
        if (xhr.status === 401) onUnauthorized();
        reject(new ApiError(kindOf(xhr.status), xhr.status, body as Problem));
      }
    };
    xhr.send(form);
  });
}

/** The offline copies of this browser (public/sw.js) go: at logout, the next user of the tablet sees none. */
export function forgetOfflineCopies(): void {
  navigator.serviceWorker?.controller?.postMessage("forget");
}

export const api = {
  get: <T>(path: string, opts?: RequestOptions) => request<T>("GET", path, undefined, opts),
  post: <T>(path: string, body?: unknown, opts?: RequestOptions) => request<T>("POST", path, body ?? {}, opts),
  patch: <T>(path: string, body: unknown, opts?: RequestOptions) => request<T>("PATCH", path, body, opts),
  del: <T>(path: string, opts?: RequestOptions) => request<T>("DELETE", path, undefined, opts),
};

/** Query string from the defined entries only. */
export function qs(params: Record<string, string | number | null | undefined>): string {
  const entries = Object.entries(params).filter(([, v]) => v !== undefined && v !== null && v !== "");
  return entries.length ? `?${new URLSearchParams(entries.map(([k, v]) => [k, String(v)])).toString()}` : "";
}
