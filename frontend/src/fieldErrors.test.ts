import { afterEach, describe, expect, it } from "vitest";

// setLang sets <html lang>; the unit tests run without a DOM.
(globalThis as { document?: unknown }).document ??= { documentElement: {} };
import { ApiError } from "./api";
import { failureText, fieldErrorText } from "./fieldErrors";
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

describe("a refused forecast", () => {
  afterEach(() => setLang("ja"));
  // Latin letters left once the file's own words (in 「」) are taken out: only units may remain.
  const latinWords = (s: string) => (s.replace(/「[^」]*」/g, "").match(/[A-Za-z]+/g) ?? []).filter((w) => !["m", "s", "km", "MiB"].includes(w));

  it("says a CSV value that is not a number with its line, column and value, in Japanese only", () => {
    const f = { field: "file", message: "CSV line 2: a value is not a number", allowed: "numbers for H1/3, T1, direction", code: "forecast_not_a_number", params: { line: 2, column: "H1/3", value: "high" } };
    setLang("ja");
    const ja = fieldErrorText(f);
    expect(ja).toBe("ファイルの2行目：列「H1/3」の「high」は数値ではありません。");
    expect(latinWords(ja)).toEqual([]);
    expect(ja).not.toContain("not a number");
    setLang("en");
    expect(fieldErrorText(f)).toBe("CSV line 2: column “H1/3”: “high” is not a number.");
  });

  it("says a sea beyond any forecast at its route point, and a stale forecast with its age", () => {
    setLang("ja");
    const sea = fieldErrorText({ field: "file", message: "route point 3: wave height 45.0 m is not a sea", allowed: "0 to 30 m", code: "forecast_wave_height_out_of_range", params: { point: 3, value: 45, min_m: 0, max_m: 30 } });
    expect(sea).toBe("3番目の航路点：有義波高 45 m は海の波としてありえない値です（0〜30 m）。");
    expect(latinWords(sea)).toEqual([]);
    const stale = fieldErrorText({ field: "issued_at", message: "the forecast was issued 13.5 h ago", code: "forecast_stale", params: { issued_at: "2026-12-16T00:00:00+00:00", age_h: 13.5, max_age_h: 12 } });
    expect(stale).toContain("予報は 13.5 時間前（2026/12/16 09:00");
    expect(stale).toContain("12 時間以内の予報が必要です");
    expect(stale).not.toContain("2026-12-16T");
    expect(fieldErrorText({ field: "provider", message: "m", code: "provider_unreachable", params: { lat: 31.2, lon: 130.5 } })).toBe(
      "配信元が応答しません（地点 31.2, 130.5）。しばらくしてから再度お試しください。",
    );
    setLang("en");
    expect(fieldErrorText({ field: "issued_at", message: "m", code: "forecast_time_no_offset", params: { value: "2026-12-16T06:00" } })).toBe(
      "The time “2026-12-16T06:00” has no UTC offset (+09:00 or Z).",
    );
  });
});

describe("failed requests", () => {
  afterEach(() => setLang("ja"));
  const tooLarge = new ApiError("invalid", 413, { status: 413, title: "Content Too Large", detail: "The request body is limited to 1048576 bytes." });
  const coded = new ApiError("invalid", 422, {
    status: 422,
    title: "Unprocessable Content",
    detail: "1 field is invalid",
    errors: [{ field: "lpp_m", message: "must be at most 40", allowed: "5–40", code: "out_of_range", params: { min: 5, max: 40 } }],
  });

  it("never puts the server's English detail into the Japanese text", () => {
    setLang("ja");
    expect(failureText(tooLarge)).toBe("入力内容に誤りがあります。赤字の項目を確認してください。");
    expect(failureText(coded)).toBe("入力内容に誤りがあります。赤字の項目を確認してください。 (5〜40の範囲で入力してください)");
    expect(failureText(new ApiError("rate_limited", 429, { status: 429, title: "Too Many Requests", detail: "Try again in 60 s." }))).not.toMatch(/[A-Za-z]/);
    expect(failureText(new ApiError("other", 413, null))).toBe("要求を処理できませんでした（HTTP 413）。");
  });

  it("adds the server's detail in English", () => {
    setLang("en");
    expect(failureText(tooLarge)).toBe("Some entries are invalid. Check the fields marked in red. (The request body is limited to 1048576 bytes.)");
  });
});

describe("ranges", () => {
  afterEach(() => setLang("ja"));
  const range = (params: Record<string, number>) => fieldErrorText({ field: "x", message: "m", code: "out_of_range", params });

  it("says an open end is open", () => {
    setLang("ja");
    expect(range({ gt: 0, le: 20 })).toBe("0より大きく20以下の値で入力してください");
    expect(range({ ge: 0, lt: 20 })).toBe("0以上20未満の値で入力してください");
    expect(range({ gt: 0, lt: 20 })).toBe("0より大きく20未満の値で入力してください");
    expect(range({ ge: 0, le: 20 })).toBe("0〜20の範囲で入力してください");
    setLang("en");
    expect(range({ gt: 0, le: 20 })).toBe("Enter a value above 0 and at most 20");
  });
});
