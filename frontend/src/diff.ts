// What changed between two revisions: particulars field by field, seat rows matched by label.
import type { Particulars, SeatRowOut } from "./types";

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
