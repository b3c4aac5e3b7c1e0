// The chart cells that change between the last approved revision and this submission: every cell
// per seat row and band, a changed one highlighted with old → new; rows added or removed marked.
import { diffCharts, type CellValue } from "../diff";
import { t } from "../i18n";
import { yellowCellText } from "../yellowRule";
import type { Chart } from "../types";
import { bandLabel } from "./ChartTable";

function cellText(c: CellValue | null, minSpeed: number): string {
  if (!c) return "–";
  return c.status === "service" ? t("cell_service") : c.status === "limit" ? `${c.speed_kn?.toFixed(1)} kn` : yellowCellText(minSpeed);
}

export function ChartDiff({ before, after }: { before: Chart; after: Chart }) {
  const d = diffCharts(before, after);
  const anyRow = d.rows.some((r) => r.kind !== "same");
  return (
    <div class="chart-diff" data-testid="chart-diff">
      <h3>{t("chart_diff_title")}</h3>
      <p class="muted">{anyRow ? t("chart_diff_count", { n: d.changed }) : t("chart_diff_none")}</p>
      <div class="table-scroll">
        <table class="list diff-table">
          <thead>
            <tr>
              <th scope="col">{t("seat_row")}</th>
              {d.bands_m.map((_, i) => (
                <th scope="col" key={i}>
                  {bandLabel(d.bands_m, i)}
                </th>
              ))}
            </tr>
          </thead>
          <tbody>
            {d.rows.map((row) => (
              <tr key={row.label} class={`diff-${row.kind}`} data-diff-row={row.label} data-kind={row.kind}>
                <th scope="row">
                  {row.label}
                  {row.kind === "added" && <span class="tag tag-added"> {t("row_new")}</span>}
                  {row.kind === "removed" && <span class="tag tag-removed"> {t("row_gone")}</span>}
                </th>
                {row.cells.map((c, i) => (
                  <td key={i} class={c.changed ? "cell-changed" : ""} data-changed={c.changed ? "true" : undefined}>
                    {c.changed ? (
                      <>
                        <del>{cellText(c.before, before.min_speed_kn)}</del> → <ins>{cellText(c.after, after.min_speed_kn)}</ins>
                      </>
                    ) : (
                      cellText(c.after ?? c.before, after.min_speed_kn)
                    )}
                  </td>
                ))}
              </tr>
            ))}
          </tbody>
        </table>
      </div>
    </div>
  );
}
