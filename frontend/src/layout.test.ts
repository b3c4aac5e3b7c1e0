import { describe, expect, it } from "vitest";
import { layoutWarnings, MIN_PITCH_M, parseRows } from "./components/LayoutEditor";

const row = (label: string, value: number, key = 0) => ({ key, label, seats: 10, position: { ref: "ss" as const, value } });

describe("layout warnings", () => {
  it("is quiet for rows in order and a pitch apart", () => {
    expect(layoutWarnings([row("A", 8), row("B", 7), row("C", 6)], 20)).toEqual([]);
  });

  it("flags a row that turns back and two rows closer than a seat pitch", () => {
    const w = layoutWarnings([row("A", 8), row("B", 6), row("C", 7)], 20);
    expect(w).toContainEqual({ kind: "order", label: "C" });
    // 0.3 ss on a 20 m hull is 0.6 m, under the pitch
    const close = layoutWarnings([row("A", 8), row("B", 7.7)], 20);
    expect(close).toHaveLength(1);
    expect(close[0]).toMatchObject({ kind: "close", a: "B", b: "A" });
    expect((close[0] as { gap_m: number }).gap_m).toBeLessThan(MIN_PITCH_M);
  });
});

describe("pasting rows", () => {
  it("reads tab-separated label, seats, position and skips a header", () => {
    const r = parseRows("列名\t座席数\t位置\n1列目\t12\t8.0\n2列目\t１２\t7.2\n", "ss");
    expect(r.bad).toEqual([]);
    expect(r.rows).toEqual([
      { label: "1列目", seats: 12, position: { ref: "ss", value: 8 } },
      { label: "2列目", seats: 12, position: { ref: "ss", value: 7.2 } },
    ]);
  });

  it("names the lines it cannot read", () => {
    expect(parseRows("A\t12\t8\nB\ttwelve\t7\n", "from_fp_m").bad).toEqual([2]);
  });
});
