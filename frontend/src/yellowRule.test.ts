import { describe, expect, it, vi } from "vitest";
import { setLang } from "./i18n";
import { setYellowRule, yellowCellText, yellowLegendText, yellowRule } from "./yellowRule";

// setLang writes <html lang>; the node test environment has no document.
function switchTo(lang: "ja" | "en") {
  vi.stubGlobal("document", { documentElement: {} });
  setLang(lang);
  vi.unstubAllGlobals();
}

describe("the yellow rule (issue 24 item 9)", () => {
  it("is close unless the organisation chose min_speed", () => {
    setYellowRule(undefined);
    expect(yellowRule()).toBe("close");
    setYellowRule("min_speed");
    expect(yellowRule()).toBe("min_speed");
    setYellowRule("anything else");
    expect(yellowRule()).toBe("close");
  });

  it("prints the legend and the cells in the sheet's words, Japanese and English", () => {
    switchTo("ja");
    setYellowRule("close");
    expect(yellowLegendText(5)).toBe("黄「閉鎖」：座席列を閉鎖し、旅客を座らせない範囲（最低速度5ノットでも基準を超える）");
    expect(yellowCellText(5)).toBe("閉鎖");
    setYellowRule("min_speed");
    expect(yellowLegendText(5)).toBe("黄「5ノット以下」：最低速度（5ノット）以下で航行すべき範囲");
    expect(yellowCellText(5)).toBe("5ノット以下");
    expect(yellowLegendText(5)).not.toMatch(/[A-Za-z]/);
    switchTo("en");
    expect(yellowLegendText(6)).toBe("Yellow “6 kn or less”: proceed at the minimum speed (6 kn) or less");
    expect(yellowCellText(6, "close")).toBe("Closed");
    switchTo("ja");
    setYellowRule("close");
  });
});
