import { describe, expect, it } from "vitest";
import { diffRevisions } from "./diff";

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
