// Public validation page: every published number against this engine (GET /api/v1/validation), with the errata.
import { useEffect, useState } from "preact/hooks";
import { api, ApiError } from "../api";
import { Banner } from "../components/fields";
import { getLang, t, useLang } from "../i18n";
import { printedCell } from "../risk";
import type { ValidationReport } from "../types";
import { chartGrids, formatRelError } from "../validation";
import { failureText } from "../fieldErrors";
import "../risk.css";

function num(x: number | null, digits = 2): string {
  return x === null ? "–" : x.toFixed(digits);
}

export function Validation() {
  useLang();
  const [report, setReport] = useState<ValidationReport | null>(null);
  const [error, setError] = useState<string | null>(null);

  useEffect(() => {
    api
      .get<ValidationReport>("/validation")
      .then((r) => setReport(r.data))
      .catch((e) => e instanceof ApiError && setError(failureText(e)));
  }, []);

  if (error) return <Banner kind="error">{error}</Banner>;
  if (!report) return <p class="muted">{t("loading")}</p>;
  const s = report.summary;
  const cases = [...new Set(report.cases.map((c) => c.case))];
  const maxError = Math.max(0, ...report.cases.map((c) => c.relative_error ?? 0));

  return (
    <div class="validation" data-testid="validation">
      <h1>{t("val_title")}</h1>
      <p>{t("val_intro")}</p>

      <section class="card" data-testid="val-summary">
        <h2>{t("val_summary")}</h2>
        <ul class="val-summary">
          <li>
            <strong data-testid="val-jci2014">
              {s.jci2014_matches} / {s.chart_cells}
            </strong>{" "}
            {t("val_sum_jci2014")}
          </li>
          <li>
            <strong data-testid="val-exact">
              {s.exact_within_tolerance} / {s.chart_cells}
            </strong>{" "}
            {t("val_sum_exact", { t: s.exact_tolerance_kn })}
          </li>
          <li>
            <strong data-testid="val-band-worst-count">{s.band_worst_differs}</strong> {t("val_sum_band_worst")}
          </li>
          <li>
            <strong data-testid="val-case-count">{s.case_values}</strong> {t("val_sum_cases", { e: formatRelError(maxError) })}
          </li>
        </ul>
        <p class="muted">{t("val_modes")}</p>
      </section>

      <section class="card">
        <h2>{t("val_cases")}</h2>
        <p class="muted">{t("val_cases_help")}</p>
        {cases.map((c) => (
          <table key={c} class="list val-cases" data-testid="val-cases">
            <caption>{t("val_case_n", { n: c })}</caption>
            <thead>
              <tr>
                <th>{t("val_quantity")}</th>
                <th>{t("val_printed")}</th>
                <th>{t("val_expected")}</th>
                <th>{t("val_computed")}</th>
                <th>{t("val_rel_error")}</th>
                <th>{t("val_note")}</th>
              </tr>
            </thead>
            <tbody>
              {report.cases
                .filter((x) => x.case === c)
                .map((x) => (
                  <tr key={x.quantity} class={x.printed !== x.expected ? "val-misprint" : x.computed === null ? "muted" : ""}>
                    <th scope="row">
                      <code>{x.quantity}</code>
                    </th>
                    <td>{x.printed}</td>
                    <td>{x.expected}</td>
                    <td>{x.computed === null ? t("val_not_computed") : x.computed.toPrecision(10)}</td>
                    <td>{formatRelError(x.relative_error)}</td>
                    <td>{getLang() === "ja" ? (x.note_ja ?? x.note) : x.note}</td>
                  </tr>
                ))}
            </tbody>
          </table>
        ))}
      </section>

      <section class="card">
        <h2>{t("val_charts")}</h2>
        <p class="muted">{t("val_charts_help")}</p>
        <div class="val-grids">
          {chartGrids(report.charts).map((g) => (
            <table key={g.vessel} class="chart-table val-grid" data-testid="val-grid">
              <caption>{g.vessel}</caption>
              <thead>
                <tr>
                  <th scope="col">{t("seat_row")}</th>
                  {g.bands.map((b) => (
                    <th scope="col" key={b}>
                      {t("band_upto", { h: b.toFixed(1) })}
                    </th>
                  ))}
                </tr>
              </thead>
              <tbody>
                {g.rows.map((row) => (
                  <tr key={row.label}>
                    <th scope="row">
                      {row.label} <span class="muted">(ss {row.ss.toFixed(1)})</span>
                    </th>
                    {row.cells.map((c, i) =>
                      c === null ? (
                        <td key={i}>–</td>
                      ) : (
                        <td
                          key={i}
                          class={c.jci2014_matches ? "val-match" : "val-mismatch"}
                          data-testid={c.jci2014_matches ? "val-cell" : "val-mismatch"}
                          title={`${t("val_mode_jci2014")} ${num(c.jci2014_kn)} kn · ${t("val_mode_exact")} ${num(c.exact_kn)} kn`}
                        >
                          <span class="val-pub">{printedCell(c.published)}</span>
                          <span class="val-line">
                            {t("val_mode_jci2014")}: {printedCell(c.jci2014)} {c.jci2014_matches ? "✓" : "✖"}
                          </span>
                          <span class="val-line">
                            {t("val_mode_exact_edge")}: {printedCell(c.exact_edge)} {c.exact_within_tolerance ? "✓" : "✖"}
                          </span>
                          <span class="val-line">
                            {t("val_mode_exact")}: {printedCell(c.exact)}
                          </span>
                        </td>
                      ),
                    )}
                  </tr>
                ))}
              </tbody>
            </table>
          ))}
        </div>
      </section>

      <section class="card" data-testid="val-band-worst">
        <h2>{t("val_band_worst")}</h2>
        <p class="muted">{t("val_band_worst_help")}</p>
        <table>
          <thead>
            <tr>
              <th>{t("val_vessel")}</th>
              <th>{t("seat_row")}</th>
              <th>{t("val_band")}</th>
              <th>{t("val_mode_exact_edge")}</th>
              <th>{t("val_mode_exact")}</th>
              <th>{t("val_at_hs")}</th>
              <th>{t("val_lower_by")}</th>
            </tr>
          </thead>
          <tbody>
            {report.charts
              .filter((c) => c.band_worst_lower_by_kn !== null)
              .map((c) => (
                <tr key={`${c.vessel}-${c.seat_row}-${c.band_m}`} data-testid="val-band-worst-row">
                  <td>{c.vessel}</td>
                  <td>{c.seat_row}</td>
                  <td>{t("band_upto", { h: c.band_m.toFixed(1) })}</td>
                  <td>{num(c.exact_edge_kn)} kn</td>
                  <td>{num(c.exact_kn)} kn</td>
                  <td>{num(c.worst_hs_m)} m</td>
                  <td>{num(c.band_worst_lower_by_kn)} kn</td>
                </tr>
              ))}
          </tbody>
        </table>
      </section>

      <section class="card">
        <h2>{t("val_impact")}</h2>
        <p class="muted">{t("val_impact_help")}</p>
        <table class="list" data-testid="val-impact">
          <thead>
            <tr>
              <th>{t("val_position")}</th>
              <th>{t("accel_g")}</th>
              <th>{t("val_pub_mps")}</th>
              <th>{t("val_comp_mps")}</th>
              <th>{t("val_pub_m")}</th>
              <th>{t("val_comp_m")}</th>
            </tr>
          </thead>
          <tbody>
            {report.impact.map((r) => (
              <tr key={r.position}>
                <th scope="row">{r.position}</th>
                <td>{r.accel_g.toFixed(2)}</td>
                {r.published_mps === null && r.computed_mps === null ? (
                  // below 1 G the passenger stays seated: neither side has an impact to give
                  <td colSpan={4} class="muted">
                    {t("risk_none")}
                  </td>
                ) : (
                  <>
                    <td>{num(r.published_mps)}</td>
                    <td>{num(r.computed_mps)}</td>
                    <td>{num(r.published_m)}</td>
                    <td>{num(r.computed_m)}</td>
                  </>
                )}
              </tr>
            ))}
          </tbody>
        </table>
      </section>

      <section class="card" data-testid="val-errata">
        <h2>{t("val_errata")}</h2>
        <p>{t("val_errata_help")}</p>
        <p class="val-limit-wave">{t("val_limit_wave")}</p>
        <table class="list">
          <thead>
            <tr>
              <th>{t("val_where")}</th>
              <th>{t("val_as_printed")}</th>
              <th>{t("val_as_used")}</th>
            </tr>
          </thead>
          <tbody>
            {report.errata.map((e) => (
              <tr key={e.where} data-testid="val-erratum">
                <th scope="row">{getLang() === "ja" ? (e.where_ja ?? e.where) : e.where}</th>
                <td>{e.printed}</td>
                <td>{getLang() === "ja" ? (e.used_ja ?? e.used) : e.used}</td>
              </tr>
            ))}
          </tbody>
        </table>
      </section>
    </div>
  );
}
