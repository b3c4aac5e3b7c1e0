import { describe, expect, it } from "vitest";
import {
  formatPosition,
  nudge,
  planScale,
  positionFromSs,
  screenXFromSs,
  snap,
  ssFromPosition,
  ssFromScreenX,
} from "./geometry";

const LPP = 30;

describe("ss ↔ metres", () => {
  it("ss 10 is the FP and ss 0 the AP", () => {
    expect(ssFromPosition({ ref: "from_fp_m", value: 0 }, LPP)).toBe(10);
    expect(ssFromPosition({ ref: "from_ap_m", value: 0 }, LPP)).toBe(0);
    expect(ssFromPosition({ ref: "from_fp_m", value: LPP }, LPP)).toBe(0);
    expect(ssFromPosition({ ref: "from_ap_m", value: LPP }, LPP)).toBe(10);
  });

  it("converts metres to ss linearly", () => {
    expect(ssFromPosition({ ref: "from_fp_m", value: 6 }, LPP)).toBe(8);
    expect(ssFromPosition({ ref: "from_ap_m", value: 7.5 }, LPP)).toBe(2.5);
    expect(ssFromPosition({ ref: "ss", value: 6.3 }, LPP)).toBe(6.3);
  });

  it("round-trips every ref", () => {
    for (const ref of ["ss", "from_fp_m", "from_ap_m"] as const) {
      for (const ss of [0, 0.1, 3.3, 5, 7.7, 10]) {
        expect(ssFromPosition(positionFromSs(ss, ref, LPP), LPP)).toBeCloseTo(ss, 9);
      }
    }
  });

  it("gives metres without float noise", () => {
    expect(positionFromSs(9.9, "from_fp_m", LPP)).toEqual({ ref: "from_fp_m", value: 0.3 });
    expect(positionFromSs(0.1, "from_ap_m", LPP)).toEqual({ ref: "from_ap_m", value: 0.3 });
  });
});

describe("screen ↔ ss", () => {
  const s = planScale(LPP, 6, 1000, 300, 50);

  it("draws to scale: one px per metre in both directions", () => {
    expect(s.pxPerM).toBeCloseTo(900 / 30, 9);
    expect(s.beamPx).toBeCloseTo(6 * s.pxPerM, 9);
    expect(s.y0).toBeCloseTo((300 - s.beamPx) / 2, 9);
  });

  it("fits a beamy hull by its beam", () => {
    const wide = planScale(10, 8, 1000, 300, 50);
    expect(wide.pxPerM).toBeCloseTo(200 / 8, 9);
  });

  it("puts AP at the left margin and FP at the right", () => {
    expect(screenXFromSs(0, s)).toBe(50);
    expect(screenXFromSs(10, s)).toBeCloseTo(950, 9);
    expect(ssFromScreenX(50, s)).toBe(0);
    expect(ssFromScreenX(950, s)).toBe(10);
    expect(ssFromScreenX(500, s)).toBe(5);
  });

  it("round-trips screen x", () => {
    for (const ss of [0, 1.234, 5, 9.99]) {
      expect(ssFromScreenX(screenXFromSs(ss, s), s)).toBeCloseTo(ss, 6);
    }
  });
});

describe("snapping", () => {
  it("snaps to 0.1 ss", () => {
    expect(snap(6.34, "ss", LPP)).toEqual({ ref: "ss", value: 6.3 });
    expect(snap(6.36, "ss", LPP)).toEqual({ ref: "ss", value: 6.4 });
  });

  it("snaps to 0.1 m from the FP", () => {
    // ss 8.123 → 5.631 m from FP → 5.6 m
    expect(snap(8.123, "from_fp_m", LPP)).toEqual({ ref: "from_fp_m", value: 5.6 });
  });

  it("snaps to 0.1 m from the AP", () => {
    // ss 2.345 → 7.035 m from AP → 7.0 m
    expect(snap(2.345, "from_ap_m", LPP)).toEqual({ ref: "from_ap_m", value: 7 });
  });

  it("keeps a dragged row on the hull", () => {
    expect(snap(-1, "ss", LPP)).toEqual({ ref: "ss", value: 0 });
    expect(snap(12, "ss", LPP)).toEqual({ ref: "ss", value: 10 });
    expect(snap(12, "from_ap_m", LPP)).toEqual({ ref: "from_ap_m", value: 30 });
    expect(snap(-3, "from_fp_m", 30.05)).toEqual({ ref: "from_fp_m", value: 30 });
  });

  it("does not step past an Lpp that is not a whole number of steps", () => {
    expect(snap(0, "from_fp_m", 30.06)).toEqual({ ref: "from_fp_m", value: 30 });
  });
});

describe("arrow-key nudging", () => {
  it("moves forward by a step in ss", () => {
    expect(nudge({ ref: "ss", value: 6.3 }, 1, LPP)).toEqual({ ref: "ss", value: 6.4 });
    expect(nudge({ ref: "ss", value: 6.3 }, -10, LPP)).toEqual({ ref: "ss", value: 5.3 });
  });

  it("moves forward as fewer metres from the FP", () => {
    expect(nudge({ ref: "from_fp_m", value: 5 }, 1, LPP)).toEqual({ ref: "from_fp_m", value: 4.9 });
    expect(nudge({ ref: "from_ap_m", value: 5 }, 1, LPP)).toEqual({ ref: "from_ap_m", value: 5.1 });
  });

  it("stops at the ends", () => {
    expect(nudge({ ref: "ss", value: 10 }, 1, LPP)).toEqual({ ref: "ss", value: 10 });
    expect(nudge({ ref: "from_fp_m", value: 0.05 }, 1, LPP)).toEqual({ ref: "from_fp_m", value: 0 });
    expect(nudge({ ref: "from_ap_m", value: 29.95 }, 5, 29.95)).toEqual({ ref: "from_ap_m", value: 29.9 });
  });

  it("formats with one decimal", () => {
    expect(formatPosition({ ref: "ss", value: 7 })).toBe("7.0");
    expect(formatPosition({ ref: "from_fp_m", value: 5.6 })).toBe("5.6");
  });
});
