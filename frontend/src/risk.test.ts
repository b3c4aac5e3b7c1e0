import { afterEach, describe, expect, it, vi } from "vitest";
import { setLang } from "./i18n";
import { flagText, formatEncounters, formatMinutes, impactLines, printedCell, riskLabel } from "./risk";
import type { CellImpact } from "./types";

const lifted: CellImpact = { accel_g: 1.5570642, lift_off: true, impact_velocity_mps: 3.1855469, max_separation_m: 0.2309328, risk: "danger", flags: [] };
const seated: CellImpact = { accel_g: 0.5121344, lift_off: false, impact_velocity_mps: null, max_separation_m: null, risk: "none", flags: [] };

// setLang writes <html lang>; the node test environment has no document.
function switchTo(lang: "ja" | "en") {
  vi.stubGlobal("document", { documentElement: {} });
  setLang(lang);
  vi.unstubAllGlobals();
}
const english = () => switchTo("en");

afterEach(() => switchTo("ja"));

describe("seat-impact wording", () => {
  it("gives each level a mark and a word, not only a colour", () => {
    english();
    expect(riskLabel("danger")).toBe("✖ Danger");
    expect(riskLabel("caution")).toBe("▲ Caution");
    expect(riskLabel("none")).toBe("○ No lift-off");
  });

  it("lists lift-off, impact velocity, separation and the acceleration used", () => {
    english();
    expect(impactLines(lifted)).toEqual([
      "✖ Danger",
      "Lift-off: yes",
      "Seat-impact velocity: 3.19 m/s",
      "Largest separation: 0.23 m",
      "Downward acceleration used: 1.56 G (at the service speed)",
    ]);
  });

  it("leaves out impact numbers when the passenger stays seated", () => {
    english();
    expect(impactLines(seated)).toEqual(["○ No lift-off", "Lift-off: no", "Downward acceleration used: 0.51 G (at the service speed)"]);
  });

  it("speaks Japanese by default", () => {
    expect(impactLines(lifted).slice(0, 3)).toEqual(["✖ 危険", "浮き上がり：あり", "着座衝撃速度：3.19 m/s"]);
  });

  it("shows a missing number as a dash", () => {
    english();
    expect(impactLines({ ...lifted, max_separation_m: null })[3]).toBe("Largest separation: – m");
  });
});

describe("voyage and briefing numbers", () => {
  it("rounds the encounter count to whole waves, grouped", () => {
    expect(formatEncounters(3199.28)).toBe("N=3,199");
    expect(formatEncounters(25530.6)).toBe("N=25,531");
  });

  it("rounds minutes and shows none without a route", () => {
    expect(formatMinutes(91.738)).toBe("92");
    expect(formatMinutes(0)).toBe("0");
    expect(formatMinutes(null)).toBe("–");
  });

  it("words the published chart codes as the sheet does", () => {
    english();
    expect(printedCell("SERVICE")).toBe("Service");
    expect(printedCell("LE5")).toBe("5 kn or less");
    expect(printedCell("27.9")).toBe("27.9 kn");
  });
});

describe("flags in the user's language", () => {
  it("words a seat impact beyond the model's range, with no velocity", () => {
    const beyond: CellImpact = { ...lifted, impact_velocity_mps: null, max_separation_m: null, flags: ["froude_extrapolated", "impact_model_range"] };
    const lines = impactLines(beyond);
    expect(lines).toContain("着座衝撃速度：– m/s");
    expect(lines.slice(-2)).toEqual(["フルード数が1.36超：水槽試験データ範囲外の外挿", "着座衝撃が浮き上がりモデルの適用範囲外：危険として扱い、衝突速度は示さない"]);
    english();
    expect(flagText("steep_sea")).toBe("sea steeper than the tank data (T1 below 3.86·√H1/3)");
    expect(flagText("unknown_code")).toBe("unknown_code");
  });
});
