// Organisation webhooks (events out): endpoints with their event types, the secret shown once, the
// delivery log per endpoint with "send again", and endpoints the server stopped after repeated failures.
import { useEffect, useState } from "preact/hooks";
import { api, ApiError, qs } from "../api";
import { t, useLang, type MsgKey } from "../i18n";
import type { components } from "../api.gen";
import type { Delivery, Page, Webhook } from "../types";
import { formatDate } from "../views/VesselEditor";
import { failureText } from "../fieldErrors";
import { Banner, Field, TextInput, problemMessage, type FieldErrors } from "./fields";

export const EVENT_TYPES = [
  "submission.submitted",
  "submission.approved",
  "submission.rejected",
  "submission.withdrawn",
  "approval.revoked",
  "approval.superseded",
  "chart.reissued",
  "recording.added",
] as const satisfies readonly EventType[];
export type EventType = components["schemas"]["WebhookCreate"]["event_types"][number];
// The form offers every type the API has: the build fails naming a generated type missing above.
const everyTypeListed: [Exclude<EventType, (typeof EVENT_TYPES)[number]>] extends [never] ? true : never = true;
void everyTypeListed;

const typeLabel = (type: EventType) => t(`wh_type_${type.replace(".", "_")}` as MsgKey);
const STATUS_BADGE: Record<Delivery["status"], string> = {
  pending: "badge-submitted",
  delivered: "badge-approved",
  failed: "badge-rejected",
  cancelled: "badge-withdrawn",
};

// The server's error text is English; the screen says what happened in the user's language and keeps
// the raw text as a tooltip for whoever debugs the receiver.
function outcome(d: Delivery): string {
  if (d.last_status_code !== null) return t("wh_http_status", { code: d.last_status_code });
  if (d.last_error) return t("wh_no_answer");
  return "–";
}

export function Webhooks() {
  useLang();
  const [hooks, setHooks] = useState<Webhook[] | null>(null);
  const [error, setError] = useState<string | null>(null);
  const [url, setUrl] = useState("");
  const [types, setTypes] = useState<EventType[]>([...EVENT_TYPES]);
  const [fieldErrors, setFieldErrors] = useState<FieldErrors>({});
  const [secret, setSecret] = useState<string | null>(null);
  const [open, setOpen] = useState<string | null>(null);
  const [log, setLog] = useState<Delivery[] | null>(null);

  const load = () =>
    api
      .get<Page<Webhook>>(`/webhooks${qs({ limit: 200 })}`)
      .then((r) => {
        setHooks(r.data.items);
        setError(null);
      })
      .catch((e) => e instanceof ApiError && setError(failureText(e)));
  const loadLog = (id: string) =>
    api
      .get<Page<Delivery>>(`/webhooks/${id}/deliveries${qs({ limit: 50 })}`)
      .then((r) => setLog(r.data.items))
      .catch((e) => e instanceof ApiError && setError(failureText(e)));
  useEffect(() => {
    load();
  }, []);

  const guard = async (f: () => Promise<unknown>) => {
    try {
      await f();
    } catch (err) {
      if (err instanceof ApiError) setError(failureText(err));
      else throw err;
    }
  };

  const create = async (e: Event) => {
    e.preventDefault();
    setFieldErrors({});
    try {
      const res = await api.post<{ secret: string }>("/webhooks", { url, event_types: types });
      setSecret(res.data.secret);
      setUrl("");
      load();
    } catch (err) {
      if (!(err instanceof ApiError)) throw err;
      const errs: FieldErrors = {};
      for (const f of err.fieldErrors) errs[f.field.split(".")[0]] = problemMessage(f.message, f.allowed);
      setFieldErrors(errs);
      if (!err.fieldErrors.length) setError(failureText(err));
    }
  };

  const toggleType = (type: EventType) =>
    setTypes((now) => (now.includes(type) ? now.filter((x) => x !== type) : [...now, type]));

  const showLog = (id: string) => {
    if (open === id) {
      setOpen(null);
      return;
    }
    setOpen(id);
    setLog(null);
    loadLog(id);
  };

  const remove = (h: Webhook) =>
    window.confirm(t("wh_delete_confirm")) &&
    guard(async () => {
      await api.del(`/webhooks/${h.id}`);
      if (open === h.id) setOpen(null);
      load();
    });

  const enable = (h: Webhook) =>
    guard(async () => {
      await api.post(`/webhooks/${h.id}/enable`);
      load();
      if (open === h.id) loadLog(h.id);
    });

  const resend = (hookId: string, d: Delivery) =>
    guard(async () => {
      await api.post(`/webhooks/${hookId}/deliveries/${d.id}/retry`);
      loadLog(hookId);
    });

  const stopped = (hooks ?? []).filter((h) => !h.enabled);
  const openHook = (hooks ?? []).find((h) => h.id === open);
  return (
    <section class="card" data-testid="webhooks">
      <h2>{t("wh_title")}</h2>
      <p class="muted">{t("wh_help")}</p>
      {error && <Banner kind="error">{error}</Banner>}
      {stopped.map((h) => (
        <Banner kind="warning" key={h.id}>
          <span data-testid="webhook-stopped">
            {t("wh_stopped", { url: h.url, n: h.consecutive_failures, at: formatDate(h.disabled_at) })}
          </span>
        </Banner>
      ))}
      {secret && (
        <Banner kind="warning">
          {t("wh_secret_once")} <code class="mono" data-testid="new-webhook-secret">{secret}</code>
        </Banner>
      )}
      {hooks && hooks.length === 0 && <p class="muted">{t("wh_none")}</p>}
      {hooks && hooks.length > 0 && (
        <table class="list" data-testid="webhook-list">
          <thead>
            <tr>
              <th>{t("wh_url")}</th>
              <th>{t("wh_event_types")}</th>
              <th>{t("filter_status")}</th>
              <th>{t("created_at")}</th>
              <th />
            </tr>
          </thead>
          <tbody>
            {hooks.map((h) => (
              <tr key={h.id} data-webhook={h.url}>
                <td class="mono">{h.url}</td>
                <td>{EVENT_TYPES.filter((x) => h.event_types.includes(x)).map(typeLabel).join("、")}</td>
                <td>
                  <span class={`badge ${h.enabled ? "badge-approved" : "badge-revoked"}`}>{h.enabled ? t("wh_enabled") : t("wh_disabled")}</span>
                </td>
                <td>{formatDate(h.created_at)}</td>
                <td>
                  <button class="btn btn-small" onClick={() => showLog(h.id)} aria-expanded={open === h.id}>
                    {t("wh_log")}
                  </button>{" "}
                  {!h.enabled && (
                    <button class="btn btn-small btn-primary" onClick={() => enable(h)}>
                      {t("wh_enable")}
                    </button>
                  )}{" "}
                  <button class="btn btn-small btn-danger" onClick={() => remove(h)}>
                    {t("wh_delete")}
                  </button>
                </td>
              </tr>
            ))}
          </tbody>
        </table>
      )}
      {open && (
        <div data-testid="delivery-log">
          <h3>{t("wh_log")}</h3>
          {log && log.length === 0 && <p class="muted">{t("wh_log_empty")}</p>}
          {log && log.length > 0 && (
            <table class="list">
              <thead>
                <tr>
                  <th>{t("wh_event")}</th>
                  <th>{t("wh_event_at")}</th>
                  <th>{t("filter_status")}</th>
                  <th>{t("wh_attempts")}</th>
                  <th>{t("wh_last_result")}</th>
                  <th>{t("wh_last_attempt")}</th>
                  <th />
                </tr>
              </thead>
              <tbody>
                {log.map((d) => (
                  <tr key={d.id} data-delivery={d.event_id}>
                    <td>{typeLabel(d.event_type)}</td>
                    <td>{formatDate(d.event_at)}</td>
                    <td>
                      <span class={`badge ${STATUS_BADGE[d.status]}`}>{t(`wh_status_${d.status}` as MsgKey)}</span>
                      {d.status === "pending" && d.next_attempt_at && d.attempts > 0 && openHook?.enabled && (
                        <span class="muted"> {t("wh_next_attempt", { at: formatDate(d.next_attempt_at) })}</span>
                      )}
                    </td>
                    <td>{d.attempts}</td>
                    <td title={d.last_error ?? undefined}>{outcome(d)}</td>
                    <td>{formatDate(d.last_attempt_at)}</td>
                    <td>
                      {d.status !== "pending" && (
                        <button class="btn btn-small" onClick={() => resend(open, d)}>
                          {t("wh_send_again")}
                        </button>
                      )}
                    </td>
                  </tr>
                ))}
              </tbody>
            </table>
          )}
        </div>
      )}
      <form class="inline-form" onSubmit={create}>
        <Field field="url" label={t("wh_url")} error={fieldErrors.url}>
          <TextInput field="url" value={url} onValue={setUrl} error={fieldErrors.url} required />
        </Field>
        <fieldset class="field event-types" data-testid="webhook-types">
          <legend>{t("wh_event_types")}</legend>
          {EVENT_TYPES.map((type) => (
            <label key={type} class="checkbox">
              <input type="checkbox" checked={types.includes(type)} onChange={() => toggleType(type)} /> {typeLabel(type)}
            </label>
          ))}
          {fieldErrors.event_types && <div class="field-error">{fieldErrors.event_types}</div>}
        </fieldset>
        <button class="btn btn-primary" type="submit">
          {t("wh_add")}
        </button>
      </form>
    </section>
  );
}
