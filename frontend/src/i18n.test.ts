import { describe, expect, it } from "vitest";
import { MESSAGES, t } from "./i18n";

const placeholders = (s: string) => [...s.matchAll(/\{(\w+)\}/g)].map((m) => m[1]).sort();

describe("i18n table", () => {
  it("has every string in Japanese and English", () => {
    for (const [key, m] of Object.entries(MESSAGES)) {
      expect(m.ja.trim(), key).not.toBe("");
      expect(m.en.trim(), key).not.toBe("");
    }
  });

  it("uses the same placeholders in both languages", () => {
    for (const [key, m] of Object.entries(MESSAGES)) expect(placeholders(m.ja), key).toEqual(placeholders(m.en));
  });

  it("keeps English free of Japanese script", () => {
    const kana = /[\u3040-\u30ff\u4e00-\u9fff]/;
    for (const [key, m] of Object.entries(MESSAGES)) {
      if (key !== "lang_toggle") expect(kana.test(m.en), key).toBe(false);
    }
  });

  it("defaults to Japanese and fills placeholders", () => {
    expect(t("saved", { n: 3 })).toBe("保存しました（第3版）。");
  });
});
