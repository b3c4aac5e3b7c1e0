import { afterEach, describe, expect, it } from "vitest";

// setLang sets <html lang>; the unit tests run without a DOM.
(globalThis as { document?: unknown }).document ??= { documentElement: {} };
import { fieldErrorText } from "./fieldErrors";
import { setLang } from "./i18n";

describe("field errors from codes", () => {
  afterEach(() => setLang("ja"));

  it("speaks Japanese and English from code and params", () => {
    const f = { field: "seat_rows.0.position.value", message: "seat row 1 lies at ss 11, outside the hull", allowed: "0–10", code: "out_of_range", params: { min: 0, max: 10 } };
    setLang("ja");
    expect(fieldErrorText(f)).toBe("0〜10の範囲で入力してください");
    setLang("en");
    expect(fieldErrorText(f)).toBe("Enter a value between 0 and 10");
  });

  it("falls back to the server's message without a code", () => {
    setLang("ja");
    expect(fieldErrorText({ field: "x", message: "too big", allowed: "0–10" })).toBe("too big（許容範囲: 0–10）");
  });

  it("keeps the allowed text when a range code has no params", () => {
    setLang("ja");
    expect(fieldErrorText({ field: "x", message: "m", allowed: "0–10", code: "out_of_range", params: null })).toBe("範囲外の値です（許容範囲: 0–10）");
  });

  it("says a refused recording's problem with its column, row and value", () => {
    const f = { field: "file", message: "bad.csv: column 'az', row 42: 'abc' is not a number", allowed: "decimal numbers", code: "file_not_a_number", params: { file: "bad.csv", column: "az", row: 42, value: "abc", decimal_comma: false } };
    setLang("ja");
    expect(fieldErrorText(f)).toBe("bad.csv の列「az」、42行目：「abc」は数値ではありません。");
    setLang("en");
    expect(fieldErrorText(f)).toBe("bad.csv, column “az”, row 42: “abc” is not a number.");
    setLang("ja");
    expect(fieldErrorText({ field: "file", message: "m", code: "file_too_large", params: { size_bytes: 2 ** 26 + 1, max_bytes: 2 ** 26 } })).toBe(
      "ファイルが大きすぎます（64.1 MiB、上限 64 MiB）。",
    );
    expect(fieldErrorText({ field: "file", message: "m", code: "file_no_axis", params: { header: ["time", "pressure"] } })).toContain("見出し：time, pressure");
  });
});
