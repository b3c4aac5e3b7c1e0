// The bridge chart as on paper: one row per seat row, one column per wave-height band; green =
// service speed, orange = limit speed in kn, yellow = minimum speed or less, each with a text label.
import { useEffect, useState } from "preact/hooks";
import { t } from "../i18n";
import { yellowCellText, yellowLegendText } from "../yellowRule";
import { flagText, formatEncounters, impactLines, riskLabel } from "../risk";
import type { Chart, ChartCell, Risk } from "../types";
import "../risk.css";

// The risk shading stays on across the app's charts and re-mounts until switched off; every chart on
// the page follows the one switched.
let riskShading = false;
const riskListeners = new Set<(on: boolean) => void>();

// Band headings as on the printed sheet: each band runs up to its upper edge.
export function bandLabel(bands: number[], i: number): string {
  return t("band_upto", { h: bands[i].toFixed(1) });
}

function Cell({ cell, rowIndex, bandIndex, minSpeed, showRisk }: { cell: ChartCell; rowIndex: number; bandIndex: number; minSpeed: number; showRisk: boolean }) {
  const text =
    cell.status === "service" ? t("cell_service") : cell.status === "limit" ? `${cell.speed_kn?.toFixed(1)} kn` : yellowCellText(minSpeed);
  const impact = showRisk ? cell.impact : null;
  const tip = impact ? impactLines(impact).join("\n") : null;
  const flags = cell.flags.length ? cell.flags.map(flagText).join("\n") : null;
  return (
    <td
      class={`cell ${impact ? `risk risk-${impact.risk}` : `cell-${cell.color}`}`}
      data-testid={`cell-${rowIndex}-${bandIndex}`}
      data-status={cell.status}
      data-speed={cell.speed_kn ?? ""}
      data-risk={impact?.risk}
      data-encounters={cell.encounters ?? undefined}
      title={[tip, flags].filter(Boolean).join("\n") || undefined}
      // Focusable while shaded, so keyboard users get the numbers too (shown by CSS on focus).
      tabIndex={impact ? 0 : undefined}
    >
      <span class="cell-main">{text}</span>
      {cell.status === "limit" && !impact && <span class="cell-sub">{t("cell_limit")}</span>}
      {impact && <span class="risk-label">{riskLabel(impact.risk)}</span>}
      {cell.encounters != null && <span class="cell-n">{formatEncounters(cell.encounters)}</span>}
      {cell.flags.length > 0 && <span class="cell-flag" aria-label={t("warning")}>⚠</span>}
      {tip && (
        <span class="risk-tip" role="tooltip">
          {tip}
        </span>
      )}
    </td>
  );
}

const RISKS: Risk[] = ["danger", "caution", "none"];

export function ChartTable({ chart, busy }: { chart: Chart; busy?: boolean }) {
  const [showRisk, setShowRisk] = useState(riskShading);
  useEffect(() => {
    riskListeners.add(setShowRisk);
    return () => void riskListeners.delete(setShowRisk);
  }, []);
  const hasImpact = chart.rows.some((r) => r.cells.some((c) => c.impact));
  const voyage = chart.criterion.statistic === "voyage_max";
  return (
    <div class={`chart${busy ? " busy" : ""}`}>
      {hasImpact && (
        <div class="risk-toggle">
          <label>
            <input
              type="checkbox"
              checked={showRisk}
              data-testid="risk-toggle"
              onChange={(e) => {
                riskShading = (e.currentTarget as HTMLInputElement).checked;
                riskListeners.forEach((f) => f(riskShading));
              }}
            />{" "}
            {t("risk_toggle")}
          </label>
          {showRisk && (
            <p class="risk-note" data-testid="risk-note">
              {t("risk_note")}
            </p>
          )}
        </div>
      )}
      {voyage && (
        <p class="criterion-note" data-testid="voyage-criterion">
          {t("voyage_criterion", { name: chart.options.route?.name ?? "", km: chart.criterion.route_length_km ?? "", g: chart.criterion.threshold_g })}
        </p>
      )}
      <table class="chart-table" data-testid="chart-table">
        <caption>
          {t("wave_height")} × {t("seat_row")} · {t("service_speed_kn")} {chart.service_speed_kn} · {t("min_speed_kn")} {chart.min_speed_kn}
        </caption>
        <thead>
          <tr>
            <th scope="col">{t("seat_row")}</th>
            {chart.bands_m.map((_, i) => (
              <th scope="col" key={i}>
                {bandLabel(chart.bands_m, i)}
              </th>
            ))}
            {chart.over_top_band && <th scope="col">{t("band_over", { h: chart.over_top_band.above_m.toFixed(1) })}</th>}
          </tr>
        </thead>
        <tbody>
          {chart.rows.map((row, r) => (
            <tr key={r}>
              <th scope="row">
                {row.label} <span class="muted">(ss {row.ss.toFixed(1)})</span>
              </th>
              {row.cells.map((cell, b) => (
                <Cell key={b} cell={cell} rowIndex={r} bandIndex={b} minSpeed={chart.min_speed_kn} showRisk={showRisk} />
              ))}
              {chart.over_top_band && r === 0 && (
                <td
                  class={`cell over-top ${chart.over_top_band.advice === "suspend" ? "cell-suspend" : "cell-yellow"}`}
                  rowSpan={chart.rows.length}
                  data-testid="over-top"
                  data-advice={chart.over_top_band.advice}
                >
                  {chart.over_top_band.advice === "suspend" ? (
                    <span class="cell-main">{t("advice_suspend")}</span>
                  ) : (
                    yellowCellText(chart.min_speed_kn)
                  )}
                </td>
              )}
            </tr>
          ))}
        </tbody>
      </table>
      {showRisk && hasImpact && (
        <ul class="legend" aria-label={t("risk_legend")} data-testid="risk-legend">
          {RISKS.map((r) => (
            <li key={r}>
              <span class={`swatch risk-${r}`} /> {riskLabel(r)}: {t(`risk_legend_${r}`)}
            </li>
          ))}
        </ul>
      )}
      <ul class="legend" aria-label={t("legend")}>
        <li>
          <span class="swatch cell-green" /> {t("legend_service", { v: chart.service_speed_kn })}
        </li>
        <li>
          <span class="swatch cell-orange" /> {t("legend_limit")}
        </li>
        <li>
          <span class="swatch cell-yellow" /> <span data-testid="legend-yellow">{yellowLegendText(chart.min_speed_kn)}</span>
        </li>
        {chart.over_top_band?.advice === "suspend" && (
          <li data-testid="legend-suspend">
            <span class="swatch cell-suspend" /> {t("legend_suspend", { h: chart.over_top_band.above_m.toFixed(1) })}
          </li>
        )}
      </ul>
    </div>
  );
}
