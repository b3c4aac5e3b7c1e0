import { describe, expect, it } from "vitest";
import { diffCharts, diffRevisions } from "./diff";

const particulars = { lpp_m: 30, beam_m: 6, deadrise_deg: 15, service_speed_kn: 30, min_speed_kn: 5, lcg_ss: null };
const row = (label: string, ss: number, seats = 10) => ({ label, seats, ss, position: { ref: "ss" as const, value: ss } });

describe("revision diff", () => {
  it("finds nothing between equal revisions", () => {
    const r = { particulars, seat_rows: [row("A", 7)] };
    expect(diffRevisions(r, r)).toEqual([]);
  });

  it("lists changed particulars and moved, re-seated, added and removed rows", () => {
    const before = { particulars, seat_rows: [row("A", 7), row("B", 5), row("C", 3)] };
    const after = { particulars: { ...particulars, service_speed_kn: 28 }, seat_rows: [row("A", 7.5), row("B", 5, 12), row("D", 2)] };
    expect(diffRevisions(before, after)).toEqual([
      { kind: "particular", field: "service_speed_kn", from: 30, to: 28 },
      { kind: "row_moved", label: "A", from: 7, to: 7.5 },
      { kind: "row_seats", label: "B", from: 10, to: 12 },
      { kind: "row_added", label: "D", ss: 2 },
      { kind: "row_removed", label: "C", ss: 3 },
    ]);
  });

  it("ignores a station that differs only by rounding", () => {
    const before = { particulars, seat_rows: [row("A", 7)] };
    const after = { particulars, seat_rows: [row("A", 7.000001)] };
    expect(diffRevisions(before, after)).toEqual([]);
  });
});

describe("chart diff", () => {
  const cell = (status: "service" | "limit" | "below_min", speed_kn: number | null = null) => ({ status, speed_kn });
  const before = { bands_m: [0.5, 1], rows: [{ label: "A", cells: [cell("service"), cell("limit", 9.2)] }, { label: "B", cells: [cell("service"), cell("below_min")] }] };

  it("marks a limit speed that moves at the printed 0.1 kn, and not a change below it", () => {
    const after = { bands_m: [0.5, 1], rows: [{ label: "A", cells: [cell("service"), cell("limit", 9.9)] }, { label: "B", cells: [cell("service"), cell("below_min")] }] };
    const d = diffCharts(before, after);
    expect(d.changed).toBe(1);
    expect(d.rows[0].cells[1]).toMatchObject({ changed: true, before: { speed_kn: 9.2 }, after: { speed_kn: 9.9 } });
    expect(d.rows[1].kind).toBe("same");
    const tiny = { ...after, rows: [{ label: "A", cells: [cell("service"), cell("limit", 9.2004)] }, after.rows[1]] };
    expect(diffCharts(before, tiny).changed).toBe(0);
  });

  it("lists rows added and removed, and a band status change", () => {
    const after = { bands_m: [0.5, 1], rows: [{ label: "A", cells: [cell("limit", 20), cell("limit", 9.2)] }, { label: "C", cells: [cell("service"), cell("service")] }] };
    const d = diffCharts(before, after);
    expect(d.rows.map((r) => [r.label, r.kind])).toEqual([["A", "changed"], ["C", "added"], ["B", "removed"]]);
    expect(d.changed).toBe(1);
  });
});
