// Morning briefing: today's forecast on the vessel's current revision — per seat row the highest speed under
// the criterion within the bounding chart (approved, else the default chart; named on the page), the rows to
// close at the crossing speed, and what each slower option costs on the route; above the chart: suspend.
import { fieldErrorText } from "../fieldErrors";
import { useEffect, useState } from "preact/hooks";
import { api, ApiError, qs, requestBlob } from "../api";
import { Banner, Field, localNumberError, NumberInput, type FieldErrors } from "../components/fields";
import { getLang, t, useLang } from "../i18n";
import { yellowCellText } from "../yellowRule";
import { formatMinutes } from "../risk";
import { linkClick } from "../router";
import type { Briefing as BriefingResult, Page, Vessel, VoyageRoute, Warning } from "../types";
import { formatDate } from "./VesselEditor";
import { failureText } from "../fieldErrors";
import "../risk.css";

// The API names its query parameters; the form's fields carry the same names.
const FIELDS = ["hs", "t1", "speed", "route"] as const;

function warningText(w: Warning): string {
  return getLang() === "ja" && w.message_ja ? w.message_ja : w.message;
}

export function Briefing({ id }: { id: string }) {
  useLang();
  const [vessel, setVessel] = useState<Vessel | null>(null);
  const [routes, setRoutes] = useState<VoyageRoute[]>([]);
  const [hs, setHs] = useState<number | null>(null);
  const [t1, setT1] = useState<number | null>(null);
  const [speed, setSpeed] = useState<number | null>(null);
  const [route, setRoute] = useState("");
  const [errors, setErrors] = useState<FieldErrors>({});
  const [error, setError] = useState<string | null>(null);
  const [result, setResult] = useState<BriefingResult | null>(null);
  // When it was computed: a printed briefing says which morning it was for.
  const [computedAt, setComputedAt] = useState<string | null>(null);
  // The query the shown result answers, so the PDF is of exactly that briefing.
  const [shownQuery, setShownQuery] = useState<Record<string, number | string | null>>({});
  const [busy, setBusy] = useState(false);

  useEffect(() => {
    (async () => {
      try {
        const v = (await api.get<Vessel>(`/vessels/${id}`)).data;
        setVessel(v);
        setSpeed(v.current_revision?.particulars.service_speed_kn ?? null);
        setRoutes((await api.get<Page<VoyageRoute>>(`/vessels/${id}/routes${qs({ limit: 100 })}`)).data.items);
      } catch (e) {
        if (e instanceof ApiError) setError(failureText(e));
      }
    })();
  }, [id]);

  const run = async (e: Event) => {
    e.preventDefault();
    const errs: FieldErrors = {};
    const h = localNumberError(hs, true);
    if (h) errs.hs = h;
    const p = localNumberError(t1, false);
    if (p) errs.t1 = p;
    const s = localNumberError(speed, false);
    if (s) errs.speed = s;
    setErrors(errs);
    if (Object.keys(errs).length) return;
    setBusy(true);
    setError(null);
    try {
      const query = { hs, t1, speed, route: route || null };
      setResult((await api.get<BriefingResult>(`/vessels/${id}/briefing${qs(query)}`)).data);
      setShownQuery(query);
      setComputedAt(new Date().toISOString());
    } catch (err) {
      if (!(err instanceof ApiError)) throw err;
      setResult(null);
      const fieldErrs: FieldErrors = {};
      for (const f of err.fieldErrors) if ((FIELDS as readonly string[]).includes(f.field)) fieldErrs[f.field] = fieldErrorText(f);
      if (Object.keys(fieldErrs).length) setErrors(fieldErrs);
      else setError(failureText(err));
    } finally {
      setBusy(false);
    }
  };

  const downloadPdf = async (lang: "ja" | "en") => {
    try {
      const blob = await requestBlob(`/vessels/${id}/briefing.pdf${qs({ ...shownQuery, lang })}`);
      const url = URL.createObjectURL(blob);
      const a = document.createElement("a");
      a.href = url;
      a.download = `${vessel?.name ?? "briefing"}-briefing-${lang}.pdf`;
      document.body.appendChild(a);
      a.click();
      a.remove();
      // The click has handed the blob to the download; free it once that has started.
      setTimeout(() => URL.revokeObjectURL(url), 10_000);
    } catch (e) {
      if (e instanceof ApiError) setError(failureText(e));
    }
  };

  if (error && !vessel) return <Banner kind="error">{error}</Banner>;
  if (!vessel) return <p class="muted">{t("loading")}</p>;
  const r = result;
  // The recommended option leads; the rows table says what it says: at its speed when that is below the
  // crossing speed, every row closed when the verdict is suspend.
  const chosen = r && r.recommended_option !== null ? r.options[r.recommended_option] : null;
  const follow = r !== null && chosen !== null && chosen.speed_kn < r.crossing_speed_kn;
  const closedOnScreen = (row: BriefingResult["rows"][number]): boolean =>
    r?.verdict === "suspend" ? true : follow && chosen ? chosen.closed_rows.includes(row.label) : row.close_at_crossing;
  const headlineOk = r?.verdict === "sail";

  return (
    <div class="briefing" data-testid="briefing">
      <header class="page-head">
        <h1>
          {t("briefing_title")} · {vessel.name}
          {r && (
            <span class="muted rev-no">
              {" "}
              {t("revision")} {r.vessel.revision}
            </span>
          )}
        </h1>
        <div class="actions no-print">
          <a class="btn" href={`/vessels/${id}`} onClick={linkClick}>
            {t("back")}
          </a>
          <a class="btn" href={`/vessels/${id}/departures`} onClick={linkClick} data-testid="departures-link">
            {t("dep_link")}
          </a>
          {r && (
            <button class="btn" onClick={() => window.print()} data-testid="briefing-print">
              {t("print")}
            </button>
          )}
          {r && (
            <>
              <button class="btn" onClick={() => void downloadPdf("ja")} data-testid="briefing-pdf-ja">
                {t("download_pdf_ja")}
              </button>
              <button class="btn" onClick={() => void downloadPdf("en")} data-testid="briefing-pdf-en">
                {t("download_pdf_en")}
              </button>
            </>
          )}
        </div>
      </header>

      <form class="card briefing-form" onSubmit={run}>
        <div class="form-grid">
          <Field field="hs" label={t("briefing_hs")} error={errors.hs}>
            <NumberInput field="hs" value={hs} onValue={setHs} error={errors.hs} />
          </Field>
          <Field field="t1" label={t("briefing_t1")} error={errors.t1}>
            <NumberInput field="t1" value={t1} onValue={setT1} error={errors.t1} />
          </Field>
          <Field field="speed" label={t("briefing_speed")} error={errors.speed}>
            <NumberInput field="speed" value={speed} onValue={setSpeed} error={errors.speed} />
          </Field>
          <Field field="route" label={t("briefing_route")} error={errors.route}>
            <select id="f-route" value={route} onChange={(e) => setRoute((e.currentTarget as HTMLSelectElement).value)}>
              <option value="">{t("briefing_no_route")}</option>
              {routes.map((x) => (
                <option key={x.id} value={x.id}>
                  {x.name} ({x.length_km} km)
                </option>
              ))}
            </select>
          </Field>
        </div>
        <p class="muted">{t("briefing_help")}</p>
        <button class="btn btn-primary" type="submit" disabled={busy} data-testid="briefing-run">
          {busy ? t("loading") : t("briefing_run")}
        </button>
      </form>
      {error && <Banner kind="error">{error}</Banner>}

      {r && (
        <section class="card briefing-result" data-testid="briefing-result">
          <p class="briefing-sea" data-testid="briefing-sea">
            {t("briefing_computed_at", { at: formatDate(computedAt) })}
            <br />
            {t("briefing_sea", { hs: r.sea.hs_m.toFixed(2), t1: r.sea.t1_s.toFixed(2) })} {r.sea.tied && <span class="muted">{t("briefing_tied")}</span>}
            <br />
            {t("briefing_crossing", { v: r.crossing_speed_kn })}
            {r.route && (
              <>
                {" · "}
                {t("briefing_on_route", { name: r.route.name, km: r.route.length_km })}
              </>
            )}
          </p>
          {r.warnings.map((w, i) => (
            <div key={i} class="field-warning" data-testid="briefing-warning">
              <span class="tag tag-warning">{t("warning")}</span> {warningText(w)}
            </div>
          ))}
          <div class={`briefing-headline ${headlineOk ? "verdict-ok" : r.verdict === "suspend" ? "verdict-close" : "verdict-act"}`} data-testid="briefing-headline">
            <p class="briefing-verdict" data-testid="briefing-verdict" data-verdict={r.verdict} data-recommended={r.recommended_option ?? undefined}>
              {r.messages[getLang()].verdict}
            </p>
            {r.messages[getLang()].alternatives.length > 0 && (
              <div class="briefing-alternatives" data-testid="briefing-alternatives">
                <span class="muted">{t("briefing_alternatives")}</span>
                <ul>
                  {r.messages[getLang()].alternatives.map((a, i) => (
                    <li key={i} data-testid="briefing-alternative">
                      {a}
                    </li>
                  ))}
                </ul>
              </div>
            )}
          </div>
          {r.messages[getLang()].bounding_chart.map((line, i) => (
            <p key={i} class={r.bounding_chart.approved || i > 0 ? "muted" : "field-warning"} data-testid="briefing-ceiling" data-approved={String(r.bounding_chart.approved)}>
              {line}
            </p>
          ))}

          <h2>{t("briefing_rows_title")}</h2>
          <table class="list briefing-rows" data-testid="briefing-rows">
            <thead>
              <tr>
                <th>{t("seat_row")}</th>
                <th>ss</th>
                <th>{t("briefing_today")}</th>
                <th>{t("briefing_chart_cell")}{r.bounding_chart.band_m !== null && ` (${t("band_upto", { h: r.bounding_chart.band_m.toFixed(1) })})`}</th>
                <th>{t("briefing_max_speed")}</th>
                <th data-testid="briefing-close-head">{follow && chosen ? t("briefing_at_recommended", { v: chosen.speed_kn.toFixed(1) }) : t("briefing_at_crossing", { v: r.crossing_speed_kn })}</th>
              </tr>
            </thead>
            <tbody>
              {r.rows.map((row) => (
                <tr key={row.label} class={closedOnScreen(row) ? "row-closed" : ""} data-testid="briefing-row" data-label={row.label} data-close={String(row.close_at_crossing)} data-shown-close={String(closedOnScreen(row))} data-status={row.status}>
                  <th scope="row">{row.label}</th>
                  <td>{row.ss.toFixed(1)}</td>
                  {/* Above the chart there is no number to act on: the row is suspended. */}
                  <td class="muted" data-testid="briefing-today">{row.computed_speed_kn === null || row.status === "suspend" ? "–" : `${row.computed_speed_kn.toFixed(1)} kn`}</td>
                  <td class="muted" data-testid="briefing-chart-cell">
                    {row.chart_cell === null
                      ? t("briefing_over_top_band")
                      : row.chart_cell.status === "service"
                        ? t("cell_service")
                        : row.chart_cell.status === "below_min"
                          ? yellowCellText(r.min_speed_kn, r.yellow_rule)
                          : `${row.chart_cell.speed_kn?.toFixed(1)} kn`}
                  </td>
                  <td data-testid="briefing-max-speed">
                    {row.status === "suspend" ? (
                      <strong>{t("briefing_suspend")}</strong>
                    ) : row.status === "service" ? (
                      t("briefing_up_to_service", { v: r.service_speed_kn })
                    ) : row.status === "below_min" ? (
                      yellowCellText(r.min_speed_kn, r.yellow_rule)
                    ) : (
                      `${row.max_speed_kn?.toFixed(1)} kn`
                    )}
                  </td>
                  <td data-testid="briefing-close-cell">{closedOnScreen(row) ? <strong class="closed-mark">✖ {t("briefing_close")}</strong> : <span>○ {t("briefing_open")}</span>}</td>
                </tr>
              ))}
            </tbody>
          </table>

          <h2>{t("briefing_options_title")}</h2>
          {r.verdict === "suspend" && <p data-testid="briefing-no-options">{t("briefing_no_options_suspend")}</p>}
          {r.options.length > 0 && (
            <>
              {!r.route && <p class="muted">{t("briefing_options_no_route")}</p>}
              <table class="list briefing-options" data-testid="briefing-options">
                <thead>
                  <tr>
                    <th>{t("briefing_closed_rows")}</th>
                    <th>{t("speed_kn")}</th>
                    <th>{t("briefing_passage_min")}</th>
                    <th>{t("briefing_delay_min")}</th>
                  </tr>
                </thead>
                <tbody>
                  {r.options.map((o, i) => (
                    <tr
                      key={i}
                      class={i === r.recommended_option ? "option-recommended" : ""}
                      data-testid="briefing-option"
                      data-speed={o.speed_kn}
                      data-yellow-open={o.opens_yellow_rows ? "true" : undefined}
                      data-recommended={i === r.recommended_option ? "true" : undefined}
                    >
                      <td>
                        {i === r.recommended_option && (
                          <span class="tag tag-recommended" data-testid="briefing-option-recommended">
                            {t("briefing_recommended")}
                          </span>
                        )}{" "}
                        {o.closed_rows.length ? o.closed_rows.join(", ") : t("briefing_none_closed")}
                        {o.opens_yellow_rows && (
                          <span class="muted" data-testid="briefing-option-yellow">
                            {" "}
                            ({t(r.yellow_rule === "close" ? "briefing_other_rule" : "briefing_yellow_open")})
                          </span>
                        )}
                      </td>
                      <td>{o.opens_yellow_rows ? t("briefing_speed_or_less", { v: o.speed_kn.toFixed(1) }) : o.speed_kn.toFixed(1)}</td>
                      <td>{formatMinutes(o.passage_min)}</td>
                      <td>{formatMinutes(o.delay_min)}</td>
                    </tr>
                  ))}
                </tbody>
              </table>
            </>
          )}
          <p class="muted">{t("briefing_model_note")}</p>
        </section>
      )}
    </div>
  );
}
