// Geometry of the seating-layout editor: square stations (ss), metres from FP or AP, and screen x.
// ss 0 is the AP and ss 10 the FP (the engine's convention: the station ratio is 1 at ss 10).
// The plan view draws the bow to the right, so screen x grows with ss.

export type PositionRef = "ss" | "from_fp_m" | "from_ap_m";

export interface Position {
  ref: PositionRef;
  value: number;
}

export const SS_MIN = 0;
export const SS_MAX = 10;

/** Rounds away binary noise so 0.1 steps print as 0.1, not 0.30000000000000004. */
export function round(value: number, decimals = 6): number {
  const f = 10 ** decimals;
  return Math.round(value * f) / f;
}

export function clamp(value: number, lo: number, hi: number): number {
  return Math.min(hi, Math.max(lo, value));
}

export function ssFromPosition(pos: Position, lppM: number): number {
  switch (pos.ref) {
    case "ss":
      return pos.value;
    case "from_fp_m":
      return round(SS_MAX - (pos.value / lppM) * SS_MAX);
    case "from_ap_m":
      return round((pos.value / lppM) * SS_MAX);
  }
}

export function positionFromSs(ss: number, ref: PositionRef, lppM: number): Position {
  switch (ref) {
    case "ss":
      return { ref, value: round(ss) };
    case "from_fp_m":
      return { ref, value: round(((SS_MAX - ss) / SS_MAX) * lppM) };
    case "from_ap_m":
      return { ref, value: round((ss / SS_MAX) * lppM) };
  }
}

/** Grid step of a reference: 0.1 ss, or 0.1 m from the FP or the AP. */
export const SNAP_STEP = 0.1;

/** The value of the position in `ref` units, snapped to the step and kept on the hull (0–Lpp, ss 0–10). */
export function snap(ss: number, ref: PositionRef, lppM: number, step = SNAP_STEP): Position {
  const raw = positionFromSs(clamp(ss, SS_MIN, SS_MAX), ref, lppM);
  const max = ref === "ss" ? SS_MAX : lppM;
  // Snap, then clamp: the last whole step inside the hull, not past it.
  let value = round(Math.round(raw.value / step) * step);
  if (value > max) value = round(Math.floor(max / step) * step);
  if (value < 0) value = 0;
  return { ref, value };
}

/** Moves a position by whole steps in its own units (arrow keys), staying on the hull. */
export function nudge(pos: Position, steps: number, lppM: number, step = SNAP_STEP): Position {
  const max = pos.ref === "ss" ? SS_MAX : lppM;
  // Metres from FP grow aft, so "forward" (towards higher ss) is a smaller from_fp value.
  const sign = pos.ref === "from_fp_m" ? -1 : 1;
  const snapped = round(Math.round(pos.value / step) * step);
  const value = round(clamp(snapped + sign * steps * step, 0, round(Math.floor(max / step + 1e-9) * step)));
  return { ref: pos.ref, value };
}

/** Scale of the plan view: the hull spans [x0, x0 + lpp·pxPerM] on screen. */
export interface PlanScale {
  x0: number;
  pxPerM: number;
  lppM: number;
}

export function planScale(lppM: number, beamM: number, widthPx: number, heightPx: number, marginPx: number): PlanScale & { y0: number; beamPx: number } {
  // One scale for both axes so the drawing is to scale; the narrower fit wins.
  const pxPerM = Math.min((widthPx - 2 * marginPx) / lppM, (heightPx - 2 * marginPx) / beamM);
  const beamPx = beamM * pxPerM;
  return { x0: marginPx, pxPerM, lppM, y0: (heightPx - beamPx) / 2, beamPx };
}

export function screenXFromSs(ss: number, s: PlanScale): number {
  return s.x0 + (ss / SS_MAX) * s.lppM * s.pxPerM;
}

export function ssFromScreenX(x: number, s: PlanScale): number {
  return round(((x - s.x0) / (s.lppM * s.pxPerM)) * SS_MAX);
}

/** Both ss and metres are entered to 0.1, so one decimal shows every snapped value exactly. */
export function formatPosition(pos: Position): string {
  return pos.value.toFixed(1);
}
