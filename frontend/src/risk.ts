// Seat-impact risk, voyage exposure and briefing numbers as words: pure formatting of what the API computed.
import { isMsgKey, t, type MsgKey } from "./i18n";
import type { CellImpact, Risk } from "./types";

const RISK_KEYS: Record<Risk, MsgKey> = { danger: "risk_danger", caution: "risk_caution", none: "risk_none" };
// A mark as well as a colour, so the level reads in black-and-white print and for colour-blind readers.
const RISK_MARKS: Record<Risk, string> = { danger: "✖", caution: "▲", none: "○" };

export function riskLabel(risk: Risk): string {
  return `${RISK_MARKS[risk]} ${t(RISK_KEYS[risk])}`;
}

function fixed(x: number | null, digits: number): string {
  return x === null || !Number.isFinite(x) ? "–" : x.toFixed(digits);
}

/** An envelope or model-range flag code in the user's language (the code itself if unknown). */
export function flagText(code: string): string {
  const key = `flag_${code}`;
  return isMsgKey(key) ? t(key) : code;
}

/** The cell's numbers, one per line, for its tooltip. */
export function impactLines(impact: CellImpact): string[] {
  const lines = [riskLabel(impact.risk), t("impact_lift_off", { v: t(impact.lift_off ? "yes" : "no") })];
  if (impact.lift_off) {
    lines.push(t("impact_velocity", { v: fixed(impact.impact_velocity_mps, 2) }));
    lines.push(t("impact_separation", { v: fixed(impact.max_separation_m, 2) }));
  }
  lines.push(t("impact_accel", { v: fixed(impact.accel_g, 2) }));
  return lines.concat(impact.flags.map(flagText));
}

/** The route's encounter count as printed in a cell: whole waves, grouped. */
export function formatEncounters(n: number): string {
  return t("encounters_n", { n: Math.round(n).toLocaleString("en-US") });
}

/** Minutes to the nearest whole minute; a passage without a route has none. */
export function formatMinutes(min: number | null): string {
  return min === null || !Number.isFinite(min) ? "–" : String(Math.round(min));
}

/** A published chart cell from the validation data ("SERVICE", "LE5", "10.6") in the sheet's words. */
export function printedCell(code: string): string {
  if (code === "SERVICE") return t("cell_service");
  const le = /^LE(\d+(?:\.\d+)?)$/.exec(code);
  if (le) return t("cell_below_min", { v: le[1] });
  return `${code} kn`;
}
