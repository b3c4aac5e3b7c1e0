// The bridge chart as on paper: one row per seat row, one column per wave-height band; green =
// service speed, orange = limit speed in kn, yellow = minimum speed or less, each with a text label.
import { t } from "../i18n";
import type { Chart, ChartCell } from "../types";

// Band headings as on the printed sheet: each band runs up to its upper edge.
export function bandLabel(bands: number[], i: number): string {
  return t("band_upto", { h: bands[i].toFixed(1) });
}

function Cell({ cell, rowIndex, bandIndex, minSpeed }: { cell: ChartCell; rowIndex: number; bandIndex: number; minSpeed: number }) {
  const text =
    cell.status === "service" ? t("cell_service") : cell.status === "limit" ? `${cell.speed_kn?.toFixed(1)} kn` : t("cell_below_min", { v: minSpeed });
  return (
    <td
      class={`cell cell-${cell.color}`}
      data-testid={`cell-${rowIndex}-${bandIndex}`}
      data-status={cell.status}
      data-speed={cell.speed_kn ?? ""}
      title={cell.flags.length ? cell.flags.join(", ") : undefined}
    >
      <span class="cell-main">{text}</span>
      {cell.status === "limit" && <span class="cell-sub">{t("cell_limit")}</span>}
      {cell.flags.length > 0 && <span class="cell-flag" aria-label={t("warning")}>⚠</span>}
    </td>
  );
}

export function ChartTable({ chart, busy }: { chart: Chart; busy?: boolean }) {
  return (
    <div class={`chart${busy ? " busy" : ""}`}>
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
                <Cell key={b} cell={cell} rowIndex={r} bandIndex={b} minSpeed={chart.min_speed_kn} />
              ))}
              {chart.over_top_band && r === 0 && (
                <td class={`cell cell-${chart.over_top_band.color} over-top`} rowSpan={chart.rows.length}>
                  {chart.over_top_band.advice === "suspend" ? t("advice_suspend") : t("cell_below_min", { v: chart.min_speed_kn })}
                </td>
              )}
            </tr>
          ))}
        </tbody>
      </table>
      <ul class="legend" aria-label={t("legend")}>
        <li>
          <span class="swatch cell-green" /> {t("legend_service", { v: chart.service_speed_kn })}
        </li>
        <li>
          <span class="swatch cell-orange" /> {t("legend_limit")}
        </li>
        <li>
          <span class="swatch cell-yellow" /> {t("legend_below_min", { v: chart.min_speed_kn })}
        </li>
      </ul>
    </div>
  );
}
