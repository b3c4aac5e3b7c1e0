// Departure planner: a route's wave forecast (uploaded or fetched) → for every departure, every sea on the
// passage briefed and per seat row the most restrictive, as a departures × seat rows grid in the chart's colours.
import { useEffect, useState } from "preact/hooks";
import { api, ApiError, postForm, qs, requestBlob } from "../api";
import { Banner, FilePick } from "../components/fields";
import { getLang, t, useLang, type MsgKey } from "../i18n";
import { yellowRule } from "../yellowRule";
import { linkClick } from "../router";
import type { DeparturesPlan, Page, PlannedDeparture, RouteForecast, Vessel, VoyageRoute } from "../types";
import { formatDate } from "./VesselEditor";
import { failureText, fieldErrorText } from "../fieldErrors";
import { downloadText, fileIssueTime, forecastSampleCsv, localInput, zoneName, type FileIssueTime } from "../samples";
import "./departures.css";

const CELL_CLASS: Record<string, string> = { service: "cell-green", limit: "cell-orange", below_min: "cell-yellow", suspend: "cell-suspend" };

function problemText(e: ApiError): string {
  // Our refusals (malformed, stale, no forecast, the provider's) say what is wrong from their code and params,
  // in the user's language; the generic text would mislead. The server's English detail only in English.
  if (e.status === 413) return t("dep_body_too_large");
  const fields = e.fieldErrors;
  if (fields.length) {
    const text = fields.map((f) => fieldErrorText(f)).join(" ");
    return e.status === 422 ? `${t("dep_refused")} ${text}` : text;
  }
  return getLang() === "en" && e.problem?.detail && e.status < 500 ? e.problem.detail : failureText(e);
}

function localTime(iso: string, zone: string): string {
  return new Date(iso).toLocaleString(getLang() === "ja" ? "ja-JP" : "en-GB", {
    timeZone: zone, month: "2-digit", day: "2-digit", hour: "2-digit", minute: "2-digit",
  });
}

function bindingText(b: PlannedDeparture["rows"][number]["binding"], zone: string): string {
  // Where and in which sea the row binds: time, distance along the route, H1/3, T1 and where T1 came from.
  const along = b.along_km === null ? "" : ` ${b.along_km.toFixed(1)} km`;
  return `${localTime(b.at, zone)}${along} H1/3 ${b.hs_m.toFixed(2)} m T1 ${b.t1_s.toFixed(1)} s — ${b.t1_from.text[getLang()]}`;
}

function cellText(row: PlannedDeparture["rows"][number]): string {
  if (row.status === "service") return t("dep_cell_service");
  if (row.status === "suspend" || row.max_speed_kn === null) return t("dep_cell_suspend");
  return row.max_speed_kn.toFixed(1);
}

// The forecast's age now, not when it was fetched: an offline copy (public/sw.js) keeps the server's
// figure of that moment.
function ageNow(forecast: RouteForecast): number {
  return (Date.now() - Date.parse(forecast.issued_at)) / 3_600_000;
}

export function Departures({ id }: { id: string }) {
  useLang();
  const [vessel, setVessel] = useState<Vessel | null>(null);
  const [routes, setRoutes] = useState<VoyageRoute[]>([]);
  const [routeId, setRouteId] = useState("");
  const [forecast, setForecast] = useState<RouteForecast | null>(null);
  const [plan, setPlan] = useState<DeparturesPlan | null>(null);
  const [hours, setHours] = useState(48);
  const [file, setFile] = useState<File | null>(null);
  const [issuedAt, setIssuedAt] = useState("");
  // A file that carries its own issue time (GRIB2, a CSV's `# issued_at:`) is not given the form's.
  const [ownIssue, setOwnIssue] = useState<FileIssueTime>(null);
  // The failure itself, said at render time: the language toggle re-says it.
  const [error, setError] = useState<{ failure: ApiError; say: (e: ApiError) => string } | null>(null);
  const [notice, setNotice] = useState<MsgKey | null>(null);
  const [busy, setBusy] = useState(false);

  useEffect(() => {
    (async () => {
      try {
        setVessel((await api.get<Vessel>(`/vessels/${id}`)).data);
        const items = (await api.get<Page<VoyageRoute>>(`/vessels/${id}/routes${qs({ limit: 100 })}`)).data.items;
        setRoutes(items);
        if (items.length) setRouteId(items[0].id);
      } catch (e) {
        if (e instanceof ApiError) setError({ failure: e, say: failureText });
      }
    })();
  }, [id]);

  const load = async (route: string, h: number) => {
    setPlan(null);
    setForecast(null);
    if (!route) return;
    try {
      setForecast((await api.get<RouteForecast>(`/vessels/${id}/routes/${route}/forecast`, { quiet: true })).data);
    } catch (e) {
      if (e instanceof ApiError && e.status === 404) return;
      if (e instanceof ApiError) setError({ failure: e, say: problemText });
      return;
    }
    try {
      setPlan((await api.get<DeparturesPlan>(`/vessels/${id}/routes/${route}/departures${qs({ hours: h })}`)).data);
      setError(null);
    } catch (e) {
      if (e instanceof ApiError) setError({ failure: e, say: problemText });
    }
  };

  useEffect(() => void load(routeId, hours), [routeId, hours]);
  const routeZone = routes.find((r) => r.id === routeId)?.timezone ?? "Asia/Tokyo";
  // The issue time starts at "now" on the route's clock; the operator corrects it to the forecast's.
  useEffect(() => setIssuedAt(localInput(new Date(), routeZone)), [routeZone]);

  const pickFile = async (picked: File | null) => {
    setFile(picked);
    setOwnIssue(picked ? fileIssueTime(await picked.slice(0, 4096).text(), picked.name) : null);
  };

  const upload = async (e: Event) => {
    e.preventDefault();
    if (!file || !routeId) return;
    setBusy(true);
    setError(null);
    setNotice(null);
    try {
      const form = new FormData();
      form.append("file", file);
      // Read again here: the pick's own reading may not be done when Load is pressed at once.
      const own = fileIssueTime(await file.slice(0, 4096).text(), file.name);
      if (issuedAt.trim() && !own) form.append("issued_at", issuedAt.trim());
      await postForm<RouteForecast>(`/vessels/${id}/routes/${routeId}/forecast`, form);
      setNotice("dep_loaded");
      await load(routeId, hours);
    } catch (err) {
      if (err instanceof ApiError) setError({ failure: err, say: problemText });
    } finally {
      setBusy(false);
    }
  };

  const fetchFromProvider = async () => {
    setBusy(true);
    setError(null);
    try {
      await api.post<RouteForecast>(`/vessels/${id}/routes/${routeId}/forecast/fetch`);
      setNotice("dep_loaded");
      await load(routeId, hours);
    } catch (err) {
      if (err instanceof ApiError) setError({ failure: err, say: problemText });
    } finally {
      setBusy(false);
    }
  };

  const downloadPdf = async () => {
    if (!plan) return;
    try {
      const lang = getLang();
      const blob = await requestBlob(`/vessels/${id}/routes/${routeId}/departures.pdf${qs({ from: plan.from, hours, lang })}`);
      const url = URL.createObjectURL(blob);
      const a = document.createElement("a");
      a.href = url;
      a.download = `${vessel?.name ?? "vessel"}-departures-${lang}.pdf`;
      document.body.appendChild(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 10_000);
    } catch (e) {
      if (e instanceof ApiError) setError({ failure: e, say: problemText });
    }
  };

  if (error && !vessel) return <Banner kind="error">{error.say(error.failure)}</Banner>;
  if (!vessel) return <p class="muted">{t("loading")}</p>;
  const zone = plan?.route.timezone ?? "Asia/Tokyo";
  const labels = plan?.departures.find((d) => d.rows.length)?.rows.map((r) => r.label) ?? [];

  return (
    <div class="departures" data-testid="departures">
      <header class="page-head">
        <h1>
          {t("dep_title")} · {vessel.name}
        </h1>
        <div class="actions no-print">
          <a class="btn" href={`/vessels/${id}/briefing`} onClick={linkClick}>
            {t("back")}
          </a>
          {plan && (
            <button class="btn" onClick={() => void downloadPdf()} data-testid="departures-pdf">
              {t("dep_pdf")}
            </button>
          )}
        </div>
      </header>

      {routes.length === 0 ? (
        <Banner kind="info">{t("dep_no_routes")}</Banner>
      ) : (
        <form class="card" onSubmit={upload} data-testid="departures-upload">
          <div class="form-grid">
            <label>
              {t("dep_route")}
              <select id="f-dep-route" value={routeId} onChange={(e) => setRouteId((e.currentTarget as HTMLSelectElement).value)}>
                {routes.map((r) => (
                  <option key={r.id} value={r.id}>
                    {r.name} ({r.length_km} km)
                  </option>
                ))}
              </select>
            </label>
            <div>
              <label for="f-dep-file">{t("dep_file")}</label>
              <FilePick id="f-dep-file" accept=".grib2,.grb2,.bin,.json,.csv,.txt,.zip,.tar,.gz,.tgz" file={file} onFile={(f) => void pickFile(f)} testid="departures-file" />
            </div>
            {ownIssue ? (
              <p class="muted" data-testid="departures-own-issue">
                {t(ownIssue === "grib2" ? "dep_issued_grib2" : "dep_issued_in_file")}
              </p>
            ) : (
              <label>
                {t("dep_issued_at", { zone: zoneName(routeZone, getLang()) })}
                <input id="f-dep-issued" type="text" value={issuedAt} data-zone={routeZone} onInput={(e) => setIssuedAt((e.currentTarget as HTMLInputElement).value)} />
              </label>
            )}
            <label>
              {t("dep_hours")}
              <select id="f-dep-hours" value={String(hours)} onChange={(e) => setHours(Number((e.currentTarget as HTMLSelectElement).value))}>
                {[12, 24, 48].map((h) => (
                  <option key={h} value={String(h)}>
                    {h}
                  </option>
                ))}
              </select>
            </label>
          </div>
          <p class="muted">
            {t("dep_upload_help", { zone: zoneName(routeZone, getLang()) })}{" "}
            <button class="btn" type="button" onClick={() => downloadText("forecast-sample.csv", forecastSampleCsv(new Date(), routeZone))} data-testid="departures-sample">
              {t("dep_sample")}
            </button>
          </p>
          <button class="btn btn-primary" type="submit" disabled={busy || !file} data-testid="departures-send">
            {busy ? t("loading") : t("dep_send")}
          </button>{" "}
          <button class="btn" type="button" disabled={busy} onClick={() => void fetchFromProvider()} data-testid="departures-fetch">
            {t("dep_fetch")}
          </button>
        </form>
      )}
      {notice && <Banner kind="success">{t(notice)}</Banner>}
      {error && (
        <Banner kind="error">
          <span data-testid="departures-error" data-code={error.failure.fieldErrors[0]?.code ?? ""}>
            {error.say(error.failure)}
          </span>
        </Banner>
      )}

      {routeId && !forecast && !error && <p class="muted" data-testid="departures-none">{t("dep_none")}</p>}
      {forecast && (
        <section class="card" data-testid="departures-forecast">
          <p class="dep-forecast">
            {t("dep_forecast", { source: forecast.source, format: forecast.format, issued: formatDate(forecast.issued_at), age: ageNow(forecast).toFixed(1), max: forecast.max_age_h })}
            <br />
            {t("dep_valid", { from: formatDate(forecast.valid_from), until: formatDate(forecast.valid_until) })}
          </p>
          {forecast.local_time_zone && (
            <p data-testid="departures-local-zone" data-zone={forecast.local_time_zone}>
              {t("dep_local_zone", { zone: zoneName(forecast.local_time_zone, getLang()) })}
            </p>
          )}
          {(forecast.stale || ageNow(forecast) > forecast.max_age_h) && <Banner kind="warning">{t("dep_stale")}</Banner>}
          {Date.now() > Date.parse(forecast.valid_until) && (
            <p class="banner banner-warning" role="status" data-testid="departures-expired">
              {t("dep_expired", { until: formatDate(forecast.valid_until) })}
            </p>
          )}
        </section>
      )}

      {plan && (
        <section class="card" data-testid="departures-plan">
          <div class="dep-scroll" tabIndex={0} role="region" aria-label={t("dep_grid_label")} data-testid="departures-scroll">
            <table class="dep-grid" data-testid="departures-grid">
              <thead>
                <tr>
                  <th>{t("dep_departure")}</th>
                  <th>{t("dep_hs")}</th>
                  <th>{t("dep_t1")}</th>
                  <th>{t("dep_heading")}</th>
                  <th>{t("dep_verdict")}</th>
                  {labels.map((l) => (
                    <th key={l}>{l}</th>
                  ))}
                </tr>
              </thead>
              <tbody>
                {plan.departures.map((d) => (
                  <tr key={d.departure_at} data-testid="departure" data-verdict={d.verdict} data-at={d.departure_at}>
                    <th scope="row">{localTime(d.departure_at, zone)}</th>
                    <td>{d.sea.hs_m.toFixed(2)}</td>
                    <td title={d.sea.t1_from.field} data-testid="departure-t1">
                      {d.sea.t1_s.toFixed(1)}
                      <br />
                      <small class="muted">{d.sea.t1_from.text[getLang()]}</small>
                    </td>
                    <td>{d.sea.heading ? t(`dep_${d.sea.heading}` as MsgKey) : "—"}</td>
                    <td class={`verdict-${d.verdict}`} title={d.problem?.detail ?? d.messages?.[getLang()]?.verdict ?? ""}>
                      {t(`dep_${d.verdict}` as MsgKey)}
                    </td>
                    {d.verdict === "no_basis"
                      ? labels.map((l) => (
                          <td key={l} class="cell-no_basis">
                            —
                          </td>
                        ))
                      : d.rows.map((row) => (
                          <td
                            key={row.label}
                            class={CELL_CLASS[row.status]}
                            data-testid="departure-cell"
                            data-status={row.status}
                            title={bindingText(row.binding, zone)}
                          >
                            {cellText(row)}
                          </td>
                        ))}
                  </tr>
                ))}
              </tbody>
            </table>
          </div>
          <div class="dep-legend">
            <span><span class="swatch cell-green" />{t("dep_cell_service")}</span>
            <span><span class="swatch cell-orange" />{t("dep_legend_limit")}</span>
            <span><span class="swatch cell-yellow" />{t(yellowRule() === "min_speed" ? "dep_legend_below_min_min_speed" : "dep_legend_below_min")}</span>
            <span><span class="swatch" style={{ background: "#9e9e9e" }} />{t("dep_suspend")}</span>
          </div>
          {plan.uncovered_departures.length > 0 && <p data-testid="departures-uncovered">{t("dep_uncovered", { n: plan.uncovered_departures.length })}</p>}
          <p class="muted">{t("dep_note")}</p>
        </section>
      )}
    </div>
  );
}
