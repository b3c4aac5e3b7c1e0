// Organisation admin: users, API tokens (a new token is shown once) and webhooks.
import { useEffect, useMemo, useState } from "preact/hooks";
import { api, ApiError, qs } from "../api";
import { Banner, Field, TextInput, type FieldErrors } from "../components/fields";
import { fieldErrorsOf } from "../fieldErrors";
import { t, useLang, type MsgKey } from "../i18n";
import { Webhooks } from "../components/Webhooks";
import type { Me, Page, Role, Token, User } from "../types";
import { setTimeZone, timeZone } from "../time";
import { setYellowRule, yellowRule, type YellowRule } from "../yellowRule";
import { formatDate } from "./VesselEditor";
import { failureText } from "../fieldErrors";

const OPERATOR_ROLES: Role[] = ["viewer", "editor", "org_admin"];

export function Admin({ me }: { me: Me }) {
  useLang();
  const [users, setUsers] = useState<User[] | null>(null);
  const [tokens, setTokens] = useState<Token[] | null>(null);
  const [usersError, setUsersError] = useState<string | null>(null);
  const [tokensError, setTokensError] = useState<string | null>(null);
  const [email, setEmail] = useState("");
  const [password, setPassword] = useState("");
  const [role, setRole] = useState<Role>("editor");
  const [tokenRole, setTokenRole] = useState<Token["role"]>("viewer");
  const [userErrors, setUserErrors] = useState<FieldErrors>({});
  const [userNotice, setUserNotice] = useState<string | null>(null);
  const [tokenName, setTokenName] = useState("");
  const [newToken, setNewToken] = useState<string | null>(null);

  const load = () => {
    api
      .get<Page<User>>(`/users${qs({ limit: 200 })}`)
      .then((r) => {
        setUsers(r.data.items);
        setUsersError(null);
      })
      .catch((e) => e instanceof ApiError && setUsersError(failureText(e)));
    api
      .get<Page<Token>>(`/tokens${qs({ limit: 200 })}`)
      .then((r) => {
        setTokens(r.data.items);
        setTokensError(null);
      })
      .catch((e) => e instanceof ApiError && setTokensError(failureText(e)));
  };
  useEffect(load, []);

  const addUser = async (e: Event) => {
    e.preventDefault();
    setUserErrors({});
    setUserNotice(null);
    try {
      await api.post("/users", { email, password, role });
      setEmail("");
      setPassword("");
      setUserNotice(t("user_added"));
      load();
    } catch (err) {
      if (!(err instanceof ApiError)) throw err;
      const errs: FieldErrors = {};
      Object.assign(errs, fieldErrorsOf(err));
      setUserErrors(errs);
      if (!err.fieldErrors.length) setUsersError(failureText(err));
    }
  };

  const [zone, setZone] = useState(me.organisation.time_zone ?? timeZone());
  const [zoneNotice, setZoneNotice] = useState<{ kind: "success" | "error"; text: string } | null>(null);
  const zones = useMemo(() => {
    const intl = Intl as unknown as { supportedValuesOf?: (k: string) => string[] };
    return intl.supportedValuesOf ? intl.supportedValuesOf("timeZone") : ["Asia/Tokyo", "UTC"];
  }, []);

  const saveZone = async (e: Event) => {
    e.preventDefault();
    try {
      const res = await api.patch<{ time_zone: string }>("/organisation", { time_zone: zone });
      setTimeZone(res.data.time_zone);
      setZoneNotice({ kind: "success", text: t("time_zone_saved") });
    } catch (err) {
      if (err instanceof ApiError) setZoneNotice({ kind: "error", text: Object.values(fieldErrorsOf(err))[0] ?? failureText(err) });
    }
  };

  const [rule, setRule] = useState<YellowRule>(me.organisation.yellow_rule ?? yellowRule());
  const [ruleNotice, setRuleNotice] = useState<{ kind: "success" | "error"; text: string } | null>(null);
  const saveRule = async (e: Event) => {
    e.preventDefault();
    try {
      const res = await api.patch<{ yellow_rule: YellowRule }>("/organisation", { yellow_rule: rule });
      setYellowRule(res.data.yellow_rule);
      setRuleNotice({ kind: "success", text: t("yellow_rule_saved") });
    } catch (err) {
      if (err instanceof ApiError) setRuleNotice({ kind: "error", text: Object.values(fieldErrorsOf(err))[0] ?? failureText(err) });
    }
  };

  const patchUser = async (u: User, patch: { role?: Role; active?: boolean }) => {
    if (patch.active === false && !window.confirm(t("deactivate_confirm"))) return;
    setUserNotice(null);
    try {
      await api.patch(`/users/${u.id}`, patch);
      if (patch.role) setUserNotice(t("role_changed"));
      load();
    } catch (err) {
      if (err instanceof ApiError) setUsersError(failureText(err));
    }
  };

  const createToken = async (e: Event) => {
    e.preventDefault();
    try {
      const res = await api.post<{ token: string }>("/tokens", { name: tokenName, role: tokenRole });
      setNewToken(res.data.token);
      setTokenName("");
      load();
    } catch (err) {
      if (err instanceof ApiError) setTokensError(failureText(err));
    }
  };

  const revoke = async (tok: Token) => {
    if (!window.confirm(t("revoke_confirm"))) return;
    try {
      await api.del(`/tokens/${tok.id}`);
      load();
    } catch (err) {
      if (err instanceof ApiError) setTokensError(failureText(err));
    }
  };

  return (
    <div>
      <header class="page-head">
        <h1>
          {t("admin_title")}: {me.organisation.name}
        </h1>
      </header>
      <section class="card">
        <h2>{t("users")}</h2>
        {usersError && <Banner kind="error">{usersError}</Banner>}
        {userNotice && <Banner kind="success">{userNotice}</Banner>}
        <table class="list" data-testid="users">
          <thead>
            <tr>
              <th>{t("email")}</th>
              <th>{t("role")}</th>
              <th>{t("created_at")}</th>
              <th>{t("filter_status")}</th>
              <th />
            </tr>
          </thead>
          <tbody>
            {(users ?? []).map((u) => (
              <tr key={u.id} data-user={u.email}>
                <td>{u.email}</td>
                <td>
                  {u.id === me.id || !OPERATOR_ROLES.includes(u.role) ? (
                    t(`role_${u.role}` as MsgKey)
                  ) : (
                    <select value={u.role} aria-label={t("role_of", { email: u.email })} data-testid="user-role" onChange={(e) => void patchUser(u, { role: (e.currentTarget as HTMLSelectElement).value as Role })}>
                      {OPERATOR_ROLES.map((r) => (
                        <option key={r} value={r}>
                          {t(`role_${r}` as MsgKey)}
                        </option>
                      ))}
                    </select>
                  )}
                </td>
                <td>{formatDate(u.created_at)}</td>
                <td>
                  <span class={`badge ${u.active ? "badge-approved" : "badge-revoked"}`}>{u.active ? t("user_active") : t("user_inactive")}</span>
                </td>
                <td>
                  {u.active && u.id !== me.id && (
                    <button class="btn btn-small btn-danger" onClick={() => void patchUser(u, { active: false })} data-testid="deactivate">
                      {t("deactivate")}
                    </button>
                  )}
                  {!u.active && (
                    <button class="btn btn-small" onClick={() => void patchUser(u, { active: true })} data-testid="reactivate">
                      {t("reactivate")}
                    </button>
                  )}
                </td>
              </tr>
            ))}
          </tbody>
        </table>
        <form class="inline-form" onSubmit={addUser}>
          <Field field="email" label={t("email")} error={userErrors.email}>
            <TextInput field="email" type="email" value={email} onValue={setEmail} error={userErrors.email} required />
          </Field>
          <Field field="password" label={t("password")} error={userErrors.password}>
            <TextInput field="password" type="password" value={password} onValue={setPassword} error={userErrors.password} autocomplete="new-password" required />
          </Field>
          <Field field="role" label={t("role")} error={userErrors.role}>
            <select id="f-role" value={role} onChange={(e) => setRole((e.currentTarget as HTMLSelectElement).value as Role)}>
              {OPERATOR_ROLES.map((r) => (
                <option key={r} value={r}>
                  {t(`role_${r}` as MsgKey)}
                </option>
              ))}
            </select>
          </Field>
          <button class="btn btn-primary" type="submit">
            {t("add_user")}
          </button>
        </form>
      </section>
      <section class="card">
        <h2>{t("time_zone")}</h2>
        {zoneNotice && <Banner kind={zoneNotice.kind}>{zoneNotice.text}</Banner>}
        <form class="inline-form" onSubmit={saveZone}>
          <Field field="time_zone" label={t("time_zone")}>
            <select id="f-time_zone" value={zone} onChange={(e) => setZone((e.currentTarget as HTMLSelectElement).value)} data-testid="time-zone">
              {zones.map((z) => (
                <option key={z} value={z}>
                  {z}
                </option>
              ))}
            </select>
          </Field>
          <button class="btn btn-primary" type="submit" data-testid="save-time-zone">
            {t("save_time_zone")}
          </button>
        </form>
      </section>
      <section class="card" data-testid="yellow-rule-card">
        <h2>{t("yellow_rule")}</h2>
        <p class="muted">{t("yellow_rule_lead")}</p>
        {ruleNotice && <Banner kind={ruleNotice.kind}>{ruleNotice.text}</Banner>}
        <form onSubmit={saveRule}>
          <fieldset>
            <legend class="sr-only">{t("yellow_rule")}</legend>
            {(["close", "min_speed"] as const).map((r) => (
              <label key={r} class="radio">
                <input type="radio" name="yellow_rule" value={r} checked={rule === r} onChange={() => setRule(r)} data-testid={`yellow-rule-${r}`} />{" "}
                {t(r === "close" ? "yellow_rule_close" : "yellow_rule_min_speed")}
              </label>
            ))}
          </fieldset>
          <button class="btn btn-primary" type="submit" data-testid="save-yellow-rule">
            {t("save_yellow_rule")}
          </button>
        </form>
      </section>
      <section class="card">
        <h2>{t("tokens")}</h2>
        {tokensError && <Banner kind="error">{tokensError}</Banner>}
        {newToken && (
          <Banner kind="warning">
            {t("token_once")} <code class="mono" data-testid="new-token">{newToken}</code>
          </Banner>
        )}
        {tokens && tokens.length === 0 && <p class="muted">{t("no_tokens")}</p>}
        {tokens && tokens.length > 0 && (
          <table class="list">
            <thead>
              <tr>
                <th>{t("token_name")}</th>
                <th>{t("token_role")}</th>
                <th>{t("created_at")}</th>
                <th>{t("last_used")}</th>
                <th />
              </tr>
            </thead>
            <tbody>
              {tokens.map((tok) => (
                <tr key={tok.id}>
                  <td>
                    {tok.name} <span class="mono muted">{tok.prefix}…</span>
                  </td>
                  <td>{t(`role_${tok.role}` as MsgKey)}</td>
                  <td>{formatDate(tok.created_at)}</td>
                  <td>{tok.last_used_at ? formatDate(tok.last_used_at) : t("never")}</td>
                  <td>
                    {tok.revoked_at ? (
                      <span class="badge badge-revoked">{t("status_revoked")}</span>
                    ) : (
                      <button class="btn btn-small btn-danger" onClick={() => revoke(tok)}>
                        {t("revoke")}
                      </button>
                    )}
                  </td>
                </tr>
              ))}
            </tbody>
          </table>
        )}
        <form class="inline-form" onSubmit={createToken}>
          <Field field="token_name" label={t("token_name")}>
            <TextInput field="token_name" value={tokenName} onValue={setTokenName} required />
          </Field>
          <Field field="token_role" label={t("token_role")}>
            <select id="f-token_role" value={tokenRole} onChange={(e) => setTokenRole((e.currentTarget as HTMLSelectElement).value as Token["role"])}>
              <option value="viewer">{t("role_viewer")}</option>
              <option value="editor">{t("role_editor")}</option>
            </select>
          </Field>
          <button class="btn btn-primary" type="submit">
            {t("create_token")}
          </button>
        </form>
      </section>
      <Webhooks />
    </div>
  );
}
