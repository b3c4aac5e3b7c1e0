import { useEffect, useState } from "preact/hooks";
import { api, ApiError } from "../api";
import { Banner, Field, TextInput } from "../components/fields";
import { t, useLang } from "../i18n";
import { navigate } from "../router";
import type { VerifyResult } from "../types";
import { formatDate } from "./VesselEditor";
import { failureText } from "../fieldErrors";

export function Verify({ number }: { number: string | null }) {
  useLang();
  const [input, setInput] = useState(number ?? "");
  const [result, setResult] = useState<VerifyResult | null>(null);
  const [error, setError] = useState<string | null>(null);

  useEffect(() => {
    setResult(null);
    setError(null);
    if (!number) return;
    api
      .get<VerifyResult>(`/verify/${encodeURIComponent(number)}`)
      .then((r) => setResult(r.data))
      .catch((e) => e instanceof ApiError && setError(e.kind === "not_found" ? t("verify_unknown") : failureText(e)));
  }, [number]);

  const headline = result && t(result.status === "valid" ? "verify_valid" : result.status === "superseded" ? "verify_superseded" : "verify_revoked");
  return (
    <div class="verify">
      <h1>{t("verify_title")}</h1>
      <form
        class="inline-form"
        onSubmit={(e) => {
          e.preventDefault();
          if (input.trim()) navigate(`/verify/${encodeURIComponent(input.trim())}`);
        }}
      >
        <Field field="approval_number" label={t("verify_help")}>
          <TextInput field="approval_number" value={input} onValue={setInput} />
        </Field>
        <button class="btn btn-primary" type="submit">
          {t("verify")}
        </button>
      </form>
      {error && <Banner kind="error">{error}</Banner>}
      {result && (
        <section class={`card verify-result verify-${result.status}`} data-testid="verify-result" data-status={result.status}>
          <h2>
            <span class="verify-mark" aria-hidden="true">
              {result.status === "valid" ? "✔" : "✖"}
            </span>{" "}
            {headline}
          </h2>
          <dl>
            <dt>{t("approval_number")}</dt>
            <dd>{result.approval_number}</dd>
            <dt>{t("vessel_name")}</dt>
            <dd>{result.vessel_name}</dd>
            {result.registration_number && (
              <>
                <dt>{t("registration_number")}</dt>
                <dd>{result.registration_number}</dd>
              </>
            )}
            <dt>{t("revision")}</dt>
            <dd>{result.revision}</dd>
            <dt>{t("approved_at")}</dt>
            <dd>{formatDate(result.approved_at)}</dd>
            <dt>{t("approving_organisation")}</dt>
            <dd>{result.approving_organisation}</dd>
            {result.superseded_by && (
              <>
                <dt>{t("superseded_by")}</dt>
                <dd>
                  <a href={`/verify/${encodeURIComponent(result.superseded_by)}`}>{result.superseded_by}</a>
                </dd>
              </>
            )}
            {result.revoked_at && (
              <>
                <dt>{t("revoked_at")}</dt>
                <dd>{formatDate(result.revoked_at)}</dd>
              </>
            )}
            <dt>{t("chart_digest")}</dt>
            <dd class="mono">{result.chart_digest}</dd>
          </dl>
        </section>
      )}
    </div>
  );
}
