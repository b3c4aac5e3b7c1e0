// One's own account (change the password) and the audit log for organisation admins and reviewers.
import { useEffect, useState } from "preact/hooks";
import { api, ApiError, qs } from "../api";
import { Banner, Field, TextInput, type FieldErrors } from "../components/fields";
import { fieldErrorsOf } from "../fieldErrors";
import { Pager } from "../components/Pager";
import { t, useLang, type MsgKey } from "../i18n";
import { formatDate } from "../time";
import type { AuditEntry, Me, Page } from "../types";
import { failureText } from "../fieldErrors";

export function Account({ me }: { me: Me }) {
  useLang();
  const [current, setCurrent] = useState("");
  const [next, setNext] = useState("");
  const [again, setAgain] = useState("");
  const [errors, setErrors] = useState<FieldErrors>({});
  const [notice, setNotice] = useState<{ kind: "success" | "error"; text: string } | null>(null);
  const [busy, setBusy] = useState(false);

  const change = async (e: Event) => {
    e.preventDefault();
    setNotice(null);
    if (next !== again) {
      setErrors({ new_password_again: t("password_mismatch") });
      return;
    }
    setErrors({});
    setBusy(true);
    try {
      await api.post("/me/password", { current_password: current, new_password: next });
      setCurrent("");
      setNext("");
      setAgain("");
      setNotice({ kind: "success", text: t("password_changed") });
    } catch (err) {
      if (!(err instanceof ApiError)) throw err;
      setErrors(fieldErrorsOf(err));
      setNotice({ kind: "error", text: failureText(err) });
    } finally {
      setBusy(false);
    }
  };

  return (
    <div>
      <header class="page-head">
        <h1>{t("account_title")}</h1>
      </header>
      <p>
        {me.email} · {me.organisation.name} · {t(`role_${me.role}` as MsgKey)}
      </p>
      <section class="card">
        <h2>{t("change_password")}</h2>
        {notice && <Banner kind={notice.kind}>{notice.text}</Banner>}
        <form class="stack-form" onSubmit={change}>
          <Field field="current_password" label={t("current_password")} error={errors.current_password}>
            <TextInput field="current_password" type="password" value={current} onValue={setCurrent} error={errors.current_password} autocomplete="current-password" required />
          </Field>
          <Field field="new_password" label={t("new_password")} error={errors.new_password}>
            <TextInput field="new_password" type="password" value={next} onValue={setNext} error={errors.new_password} autocomplete="new-password" required />
          </Field>
          <Field field="new_password_again" label={t("new_password_again")} error={errors.new_password_again}>
            <TextInput field="new_password_again" type="password" value={again} onValue={setAgain} error={errors.new_password_again} autocomplete="new-password" required />
          </Field>
          <p class="muted small">{t("password_rule")}</p>
          <button class="btn btn-primary" type="submit" disabled={busy} data-testid="change-password">
            {t("change_password")}
          </button>
        </form>
      </section>
    </div>
  );
}


const ENTITY_TYPES = ["submission", "approval", "vessel", "user", "token", "organisation"];
const AUDIT_PAGE = 25;

function brief(v: Record<string, unknown> | null): string {
  if (!v) return "";
  return Object.entries(v)
    .map(([k, x]) => `${k}: ${typeof x === "object" ? JSON.stringify(x) : String(x)}`)
    .join(", ");
}

export function AuditLog({ me }: { me: Me }) {
  useLang();
  const [entityType, setEntityType] = useState("");
  const [action, setAction] = useState("");
  const [actor, setActor] = useState("");
  const [offset, setOffset] = useState(0);
  const [page, setPage] = useState<Page<AuditEntry> | null>(null);
  const [error, setError] = useState<string | null>(null);

  useEffect(() => {
    const ctl = new AbortController();
    const timer = setTimeout(() => {
      api
        .get<Page<AuditEntry>>(`/audit${qs({ entity_type: entityType || null, action: action.trim() || null, actor: actor.trim() || null, limit: AUDIT_PAGE, offset })}`, { signal: ctl.signal })
        .then((r) => {
          setPage(r.data);
          setError(null);
        })
        .catch((e) => e instanceof ApiError && setError(failureText(e)));
    }, 200);
    return () => {
      clearTimeout(timer);
      ctl.abort();
    };
  }, [entityType, action, actor, offset]);

  const filter = (f: () => void) => {
    f();
    setOffset(0);
  };

  return (
    <div>
      <header class="page-head">
        <h1>{t("audit_title")}</h1>
      </header>
      <p class="muted">{me.organisation.kind === "inspector" ? t("audit_scope_inspector") : t("audit_scope_operator")}</p>
      <div class="filters">
        <label>
          {t("audit_entity")}{" "}
          <select value={entityType} onChange={(e) => filter(() => setEntityType((e.currentTarget as HTMLSelectElement).value))} data-testid="audit-entity">
            <option value="">{t("all")}</option>
            {ENTITY_TYPES.map((x) => (
              <option key={x} value={x}>
                {x}
              </option>
            ))}
          </select>
        </label>
        <label>
          {t("audit_action")}{" "}
          <input type="search" value={action} placeholder="submission." onInput={(e) => filter(() => setAction((e.currentTarget as HTMLInputElement).value))} data-testid="audit-action" />
        </label>
        <label>
          {t("audit_actor")}{" "}
          <input type="search" value={actor} onInput={(e) => filter(() => setActor((e.currentTarget as HTMLInputElement).value))} data-testid="audit-actor" />
        </label>
      </div>
      {error && <Banner kind="error">{error}</Banner>}
      {page === null && !error && <p class="muted">{t("loading")}</p>}
      {page && page.items.length === 0 && <p class="muted">{t("audit_empty")}</p>}
      {page && page.items.length > 0 && (
        <div class="table-scroll">
          <table class="list" data-testid="audit">
            <thead>
              <tr>
                <th scope="col">{t("audit_at")}</th>
                <th scope="col">{t("audit_actor")}</th>
                <th scope="col">{t("audit_action")}</th>
                <th scope="col">{t("audit_entity")}</th>
                <th scope="col">{t("changes")}</th>
              </tr>
            </thead>
            <tbody>
              {page.items.map((e) => (
                <tr key={e.id} data-action={e.action}>
                  <td>{formatDate(e.at)}</td>
                  <td>{e.actor}</td>
                  <td class="mono">{e.action}</td>
                  <td>
                    {e.entity_type} <span class="mono muted small">{e.entity_id.slice(0, 8)}</span>
                  </td>
                  <td class="comment-cell small">
                    {e.before && <span class="muted">{brief(e.before)} → </span>}
                    {brief(e.after)}
                  </td>
                </tr>
              ))}
            </tbody>
          </table>
        </div>
      )}
      {page && <Pager total={page.total} limit={AUDIT_PAGE} offset={offset} onOffset={setOffset} testid="audit-pager" />}
    </div>
  );
}
