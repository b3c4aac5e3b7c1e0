import { useState } from "preact/hooks";
import { api, ApiError, setCsrfToken } from "../api";
import { Banner, Field, TextInput } from "../components/fields";
import { t, useLang } from "../i18n";
import type { Me } from "../types";
import { failureText } from "../fieldErrors";

export function Login({ onLogin }: { onLogin: (me: Me) => void }) {
  useLang();
  const [email, setEmail] = useState("");
  const [password, setPassword] = useState("");
  // Asked for only when the address and password open accounts in several organisations.
  const [organisation, setOrganisation] = useState<string | null>(null);
  const [error, setError] = useState<string | null>(null);
  const [busy, setBusy] = useState(false);

  const submit = async (e: Event) => {
    e.preventDefault();
    setBusy(true);
    setError(null);
    try {
      const body = organisation ? { email, password, organisation } : { email, password };
      const res = await api.post<{ csrf_token: string }>("/auth/login", body);
      setCsrfToken(res.data.csrf_token);
      const me = await api.get<Me>("/me");
      setCsrfToken(me.data.csrf_token ?? res.data.csrf_token);
      onLogin(me.data);
    } catch (err) {
      if (!(err instanceof ApiError)) throw err;
      if (err.kind === "invalid" && err.fieldErrors.some((f) => f.field === "organisation")) {
        setOrganisation(organisation ?? "");
        setError(t("login_which_organisation"));
        return;
      }
      setError(err.status === 401 || err.kind === "invalid" ? t("login_failed") : err.kind === "rate_limited" ? t("login_rate_limited") : failureText(err));
    } finally {
      setBusy(false);
    }
  };

  return (
    <form class="card login" onSubmit={submit}>
      <h1>{t("login_title")}</h1>
      {error && <Banner kind="error">{error}</Banner>}
      <Field field="email" label={t("email")}>
        <TextInput field="email" type="email" value={email} onValue={setEmail} autocomplete="username" required />
      </Field>
      <Field field="password" label={t("password")}>
        <TextInput field="password" type="password" value={password} onValue={setPassword} autocomplete="current-password" required />
      </Field>
      {organisation !== null && (
        <Field field="organisation" label={t("login_organisation")}>
          <TextInput field="organisation" value={organisation} onValue={setOrganisation} autocomplete="organization" required />
        </Field>
      )}
      <button class="btn btn-primary" type="submit" disabled={busy} data-testid="login">
        {t("login")}
      </button>
    </form>
  );
}
