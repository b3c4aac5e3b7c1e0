// The validation report's flat list of chart cells, regrouped as the published charts are printed.
import type { ValidationReport } from "./types";

export type CellComparison = ValidationReport["charts"][number];

export interface VesselGrid {
  vessel: string;
  bands: number[];
  rows: { label: string; ss: number; cells: (CellComparison | null)[] }[];
}

/** One grid per vessel (in report order): a row per seat row, a column per band. */
export function chartGrids(cells: CellComparison[]): VesselGrid[] {
  const grids = new Map<string, { bands: Set<number>; rows: Map<string, { ss: number; byBand: Map<number, CellComparison> }> }>();
  for (const c of cells) {
    let g = grids.get(c.vessel);
    if (!g) grids.set(c.vessel, (g = { bands: new Set(), rows: new Map() }));
    g.bands.add(c.band_m);
    let row = g.rows.get(c.seat_row);
    if (!row) g.rows.set(c.seat_row, (row = { ss: c.ss, byBand: new Map() }));
    row.byBand.set(c.band_m, c);
  }
  return [...grids].map(([vessel, g]) => {
    const bands = [...g.bands].sort((a, b) => a - b);
    return {
      vessel,
      bands,
      rows: [...g.rows].map(([label, r]) => ({ label, ss: r.ss, cells: bands.map((b) => r.byBand.get(b) ?? null) })),
    };
  });
}

/** A relative error for the table: "–" when not computed, else two significant digits in e-notation. */
export function formatRelError(x: number | null): string {
  return x === null ? "–" : x === 0 ? "0" : x.toExponential(1);
}
