import { describe, expect, it } from "vitest";
import { chartGrids, formatRelError, type CellComparison } from "./validation";

const cell = (vessel: string, seat_row: string, ss: number, band_m: number, matches = true): CellComparison => ({
  vessel,
  seat_row,
  ss,
  band_m,
  published: "SERVICE",
  jci2014: "SERVICE",
  exact: "SERVICE",
  jci2014_kn: null,
  exact_kn: null,
  exact_edge: "SERVICE",
  exact_edge_kn: null,
  worst_hs_m: null,
  band_worst_lower_by_kn: null,
  jci2014_matches: matches,
  exact_within_tolerance: true,
});

describe("validation grids", () => {
  it("regroups the flat cell list per vessel, rows in order, bands sorted", () => {
    const grids = chartGrids([cell("exship1", "1", 7.6, 1.0), cell("exship1", "1", 7.6, 0.5), cell("exship1", "2", 7.2, 0.5), cell("exship2", "1", 8, 0.5, false)]);
    expect(grids.map((g) => g.vessel)).toEqual(["exship1", "exship2"]);
    expect(grids[0].bands).toEqual([0.5, 1.0]);
    expect(grids[0].rows.map((r) => r.label)).toEqual(["1", "2"]);
    expect(grids[0].rows[0].cells.map((c) => c?.band_m)).toEqual([0.5, 1.0]);
    // a row without a value in some band keeps its column
    expect(grids[0].rows[1].cells[1]).toBeNull();
    expect(grids[1].rows[0].cells[0]?.jci2014_matches).toBe(false);
  });

  it("formats relative errors compactly", () => {
    expect(formatRelError(1.19e-7)).toBe("1.2e-7");
    expect(formatRelError(0)).toBe("0");
    expect(formatRelError(null)).toBe("–");
  });
});
