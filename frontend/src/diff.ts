// What changed between two revisions: particulars field by field, seat rows matched by label.
import type { CellStatus, Particulars, SeatRowOut } from "./types";

export type Change =
  | { kind: "particular"; field: keyof Particulars; from: number | null; to: number | null }
  | { kind: "row_added"; label: string; ss: number }
  | { kind: "row_removed"; label: string; ss: number }
  | { kind: "row_moved"; label: string; from: number; to: number }
  | { kind: "row_seats"; label: string; from: number; to: number };

export const PARTICULAR_FIELDS: (keyof Particulars)[] = ["lpp_m", "beam_m", "deadrise_deg", "service_speed_kn", "min_speed_kn", "lcg_ss"];

interface Rev {
  particulars: Particulars;
  seat_rows: SeatRowOut[];
}

// Stations compare at the 0.01 ss the table shows, so a metres round-trip is not a "move".
const SS_TOLERANCE = 0.005;

export function diffRevisions(before: Rev, after: Rev): Change[] {
  const changes: Change[] = [];
  for (const field of PARTICULAR_FIELDS) {
    const a = before.particulars[field] ?? null;
    const b = after.particulars[field] ?? null;
    if (a !== b) changes.push({ kind: "particular", field, from: a, to: b });
  }
  const old = new Map(before.seat_rows.map((r) => [r.label, r]));
  const seen = new Set<string>();
  for (const row of after.seat_rows) {
    const prev = old.get(row.label);
    seen.add(row.label);
    if (!prev) {
      changes.push({ kind: "row_added", label: row.label, ss: row.ss });
      continue;
    }
    if (Math.abs(prev.ss - row.ss) > SS_TOLERANCE) changes.push({ kind: "row_moved", label: row.label, from: prev.ss, to: row.ss });
    if (prev.seats !== row.seats) changes.push({ kind: "row_seats", label: row.label, from: prev.seats, to: row.seats });
  }
  for (const row of before.seat_rows) if (!seen.has(row.label)) changes.push({ kind: "row_removed", label: row.label, ss: row.ss });
  return changes;
}

// Chart cells compared per seat row (matched by label) and wave band (matched by its upper edge),
// at the 0.1 kn the sheet prints: what the reviewer approves is the chart, not only its inputs.
export interface CellValue {
  status: CellStatus;
  speed_kn: number | null;
}

export interface ChartDiffRow {
  label: string;
  kind: "same" | "changed" | "added" | "removed";
  cells: { band_m: number; before: CellValue | null; after: CellValue | null; changed: boolean }[];
}

function sameCell(a: CellValue | null, b: CellValue | null): boolean {
  if (!a || !b) return a === b;
  if (a.status !== b.status) return false;
  return a.status !== "limit" || (a.speed_kn ?? NaN).toFixed(1) === (b.speed_kn ?? NaN).toFixed(1);
}

export function diffCharts(before: ChartLike, after: ChartLike): { bands_m: number[]; rows: ChartDiffRow[]; changed: number } {
  const bands = [...new Set([...after.bands_m, ...before.bands_m])].sort((x, y) => x - y);
  const cellsOf = (c: ChartLike, label: string) => {
    const row = c.rows.find((r) => r.label === label);
    if (!row) return null;
    return new Map(row.cells.map((cell, i) => [c.bands_m[i], { status: cell.status, speed_kn: cell.speed_kn }]));
  };
  const labels = [...after.rows.map((r) => r.label), ...before.rows.map((r) => r.label).filter((l) => !after.rows.some((r) => r.label === l))];
  let changed = 0;
  const rows = labels.map((label): ChartDiffRow => {
    const a = cellsOf(before, label);
    const b = cellsOf(after, label);
    const cells = bands.map((band_m) => {
      const x = a?.get(band_m) ?? null;
      const y = b?.get(band_m) ?? null;
      const diff = Boolean(a && b) && !sameCell(x, y);
      if (diff) changed++;
      return { band_m, before: x, after: y, changed: diff };
    });
    const kind = !a ? "added" : !b ? "removed" : cells.some((c) => c.changed) ? "changed" : "same";
    return { label, kind, cells };
  });
  return { bands_m: bands, rows, changed };
}

interface ChartLike {
  bands_m: number[];
  rows: { label: string; cells: { status: CellStatus; speed_kn: number | null }[] }[];
}
