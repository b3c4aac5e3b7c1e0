import { describe, expect, it } from "vitest";
import { fileIssueTime, forecastSampleCsv, localInput, recordingSampleCsv } from "./samples";

describe("sample files and the issue time", () => {
  it("gives now on the route's clock, without an offset", () => {
    const at = new Date("2026-12-22T09:05:00Z");
    expect(localInput(at, "Asia/Tokyo")).toBe("2026-12-22 18:05");
    expect(localInput(at, "Pacific/Auckland")).toBe("2026-12-22 22:05");
    expect(localInput(new Date("2026-12-22T15:30:00Z"), "Asia/Tokyo")).toBe("2026-12-23 00:30");
  });

  it("writes the forecast as the help describes it, in Excel's times from the hour before now", () => {
    const lines = forecastSampleCsv(new Date("2026-12-22T14:40:00Z"), "Asia/Tokyo").trimEnd().split("\r\n");
    expect(lines[0]).toBe("時刻,有義波高,平均周期,波向");
    expect(lines[1]).toMatch(/^2026\/12\/22 23:00,/);
    expect(lines[2]).toMatch(/^2026\/12\/23 2:00,/);
    expect(lines).toHaveLength(1 + 25);
  });

  it("writes a generic recording of 90 s at 50 Hz", () => {
    const lines = recordingSampleCsv().trimEnd().split("\n");
    expect(lines[0]).toBe("t,az");
    expect(lines).toHaveLength(1 + 4500);
    expect(lines.at(-1)).toMatch(/^89\.98,/);
  });

  it("tells files that carry their own issue time", () => {
    expect(fileIssueTime("GRIB\u0000\u0000")).toBe("grib2");
    expect(fileIssueTime("PK\u0003\u0004", "run.zip")).toBe("grib2");
    expect(fileIssueTime("\u001f\ufffd", "gfswave.tar.gz")).toBe("grib2");
    expect(fileIssueTime("time,H1/3,T1\n", "forecast.csv")).toBeNull();
    expect(fileIssueTime("\uFEFF# issued_at: 2026-12-22T06:00+09:00\ntime,H1/3,T1\n")).toBe("csv_comment");
    expect(fileIssueTime("# from JMA\r\n#issued_at:2026/12/22 6:00\r\n時刻,有義波高,平均周期\r\n")).toBe("csv_comment");
    expect(fileIssueTime("時刻,有義波高,平均周期\n# issued_at: 2026-12-22T06:00+09:00\n")).toBeNull();
    expect(fileIssueTime("# issued_at:\ntime,H1/3,T1\n")).toBeNull();
    expect(fileIssueTime('{"hourly": {}}')).toBeNull();
  });
});
