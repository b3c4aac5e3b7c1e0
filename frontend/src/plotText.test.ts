import { describe, expect, it } from "vitest";
import { plotText } from "./plotText";

describe("plotText", () => {
  it("escapes Plotly's markup and entities so they show as typed", () => {
    expect(plotText('<a href="https://ev.il/x">Row1</a>')).toBe('&lt;a href="https://ev.il/x"&gt;Row1&lt;/a&gt;');
    expect(plotText("&lt;b&gt;")).toBe("&amp;lt;b&amp;gt;");
    expect(plotText("客席 1列目 (ss 7.6)")).toBe("客席 1列目 (ss 7.6)");
  });
});
