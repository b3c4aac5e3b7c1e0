// What a yellow chart cell means in the organisation, its administrator's one choice (issue 24 item 9):
// "close" (the row is closed; the default, the protective one) or "min_speed" (sailed at the minimum
// speed or less, as JCI's own sheet says). The chart's legend and cells, the briefing and the departures
// grid say it in the same words as the sheet.
import { t } from "./i18n";

export type YellowRule = "close" | "min_speed";
export const DEFAULT_YELLOW_RULE: YellowRule = "close";
let rule: YellowRule = DEFAULT_YELLOW_RULE;

export function setYellowRule(value: string | null | undefined): void {
  rule = value === "min_speed" ? "min_speed" : DEFAULT_YELLOW_RULE;
}

export function yellowRule(): YellowRule {
  return rule;
}

/** A yellow cell's words: "closed", or "{v} kn or less". */
export function yellowCellText(minSpeedKn: number, r: YellowRule = rule): string {
  return r === "close" ? t("cell_below_min_close") : t("cell_below_min", { v: minSpeedKn });
}

/** The chart legend's yellow line. */
export function yellowLegendText(minSpeedKn: number, r: YellowRule = rule): string {
  return t(r === "close" ? "legend_below_min_close" : "legend_below_min", { v: minSpeedKn });
}
