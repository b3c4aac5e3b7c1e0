// Times as the organisation lives them: in its time zone (default Asia/Tokyo, where the ferries run),
// with the zone named, so an evening approval in Japan never reads as the previous day.
import { getLang } from "./i18n";

export const DEFAULT_TIME_ZONE = "Asia/Tokyo";
let zone = DEFAULT_TIME_ZONE;

export function setTimeZone(tz: string | null | undefined): void {
  zone = tz || DEFAULT_TIME_ZONE;
}

export function timeZone(): string {
  return zone;
}

export function formatDate(iso: string | null | undefined): string {
  if (!iso) return "–";
  const d = new Date(iso);
  if (Number.isNaN(d.getTime())) return iso;
  const ja = getLang() === "ja";
  return d.toLocaleString(ja ? "ja-JP" : "en-GB", {
    timeZone: zone,
    year: "numeric",
    month: "2-digit",
    day: "2-digit",
    hour: "2-digit",
    minute: "2-digit",
    timeZoneName: "short",
  });
}
