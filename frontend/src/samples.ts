// The sample files the upload screens offer: files the product itself reads (the browser tests upload
// each back), made here so the forecast's times are always fresh and in the route's time zone.

/** The wall-clock parts of `at` in `zone` (IANA). */
function parts(at: Date, zone: string): Record<"year" | "month" | "day" | "hour" | "minute", number> {
  const out: Record<string, number> = {};
  const format = new Intl.DateTimeFormat("en-CA", {
    timeZone: zone, year: "numeric", month: "numeric", day: "numeric", hour: "numeric", minute: "numeric", hourCycle: "h23",
  });
  for (const p of format.formatToParts(at)) if (p.type !== "literal") out[p.type] = Number(p.value);
  return out as Record<"year" | "month" | "day" | "hour" | "minute", number>;
}

const pad = (n: number) => String(n).padStart(2, "0");

/** `at` as the route's wall clock, "2026-12-22 18:30": the issue-time field's value (no offset: the server
 * reads it in the route's time zone, as the screen says). */
export function localInput(at: Date, zone: string): string {
  const p = parts(at, zone);
  return `${p.year}-${pad(p.month)}-${pad(p.day)} ${pad(p.hour)}:${pad(p.minute)}`;
}

/** As Excel writes a date and time in Japan ("yyyy/m/d h:mm"). */
function excelTime(at: Date, zone: string): string {
  const p = parts(at, zone);
  return `${p.year}/${p.month}/${p.day} ${p.hour}:${pad(p.minute)}`;
}

export const FORECAST_SAMPLE_HEADER = "時刻,有義波高,平均周期,波向";
const SAMPLE_STEP_H = 3;
const SAMPLE_HOURS = 72;

/** A forecast CSV as the help describes it: the Japanese header, Excel's times in the route's zone (no
 * offset), every 3 h for 72 h from the hour before `now`; no issue time in the file (the form gives it). */
export function forecastSampleCsv(now: Date, zone: string): string {
  const start = Math.floor(now.getTime() / 3_600_000) * 3_600_000;
  const lines = [FORECAST_SAMPLE_HEADER];
  for (let h = 0; h <= SAMPLE_HOURS; h += SAMPLE_STEP_H) {
    const swell = Math.sin((h / SAMPLE_HOURS) * Math.PI);
    const hs = 0.6 + 0.9 * swell;
    const t1 = 4.5 + 1.5 * swell;
    lines.push(`${excelTime(new Date(start + h * 3_600_000), zone)},${hs.toFixed(2)},${t1.toFixed(1)},45`);
  }
  return lines.join("\r\n") + "\r\n";
}

const RECORDING_RATE_HZ = 50;
const RECORDING_S = 90;
const SLAM_EVERY_S = 4;

/** A generic recording (t in s, az in G with gravity): a 0.4 Hz heave and a slam every 4 s, 90 s at 50 Hz
 * (the analysis wants at least 60 s at 20 Hz or more). */
export function recordingSampleCsv(): string {
  const lines = ["t,az"];
  for (let i = 0; i < RECORDING_RATE_HZ * RECORDING_S; i++) {
    const t = i / RECORDING_RATE_HZ;
    const since = t % SLAM_EVERY_S;
    const slam = since < 0.3 ? 1.2 * Math.exp(-since / 0.05) * Math.cos(2 * Math.PI * 8 * since) : 0;
    const az = 1 + 0.12 * Math.sin(2 * Math.PI * 0.4 * t) + slam;
    lines.push(`${t.toFixed(2)},${az.toFixed(4)}`);
  }
  return lines.join("\n") + "\n";
}

/** Saves `text` as a file named `name` (a download from the page itself: no request). */
export function downloadText(name: string, text: string): void {
  const url = URL.createObjectURL(new Blob([text], { type: "text/csv;charset=utf-8" }));
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

export type FileIssueTime = "grib2" | "csv_comment" | null;

/** Whether the chosen file carries its own issue time (GRIB2's reference time, a CSV's `# issued_at:`
 * line), so the form's prefilled "now" is not sent over it. */
export function fileIssueTime(head: string, name = ""): FileIssueTime {
  // An archive's files are GRIB2 steps (the only forecast sent as several files).
  if (head.startsWith("GRIB") || /\.(zip|tar|gz|tgz)$/i.test(name)) return "grib2";
  for (const line of head.replace(/^\uFEFF/, "").split(/\r?\n/)) {
    const s = line.trim();
    if (!s.startsWith("#")) break;
    if (/^#\s*issued_at\s*:\s*\S/i.test(s)) return "csv_comment";
  }
  return null;
}

/** The zone's own long name in the language ("日本標準時"), the IANA name where Intl has none. */
export function zoneName(zone: string, lang: "ja" | "en"): string {
  const name = new Intl.DateTimeFormat(lang === "ja" ? "ja-JP" : "en-GB", { timeZone: zone, timeZoneName: "long" })
    .formatToParts(new Date())
    .find((p) => p.type === "timeZoneName")?.value;
  return name && !/^GMT/.test(name) ? name : zone;
}
