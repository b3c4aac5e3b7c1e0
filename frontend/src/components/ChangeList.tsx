import { t, type MsgKey } from "../i18n";
import type { Change } from "../diff";

function fmt(v: number | null): string {
  return v === null ? "–" : String(v);
}

export function changeText(c: Change): string {
  switch (c.kind) {
    case "particular":
      return `${t(c.field as MsgKey)}: ${fmt(c.from)} → ${fmt(c.to)}`;
    case "row_added":
      return `${t("row_added", { label: c.label })} (ss ${c.ss.toFixed(2)})`;
    case "row_removed":
      return t("row_removed", { label: c.label });
    case "row_moved":
      return t("row_moved", { label: c.label, from: c.from.toFixed(2), to: c.to.toFixed(2) });
    case "row_seats":
      return t("row_seats", { label: c.label, from: c.from, to: c.to });
  }
}

export function ChangeList({ changes }: { changes: Change[] }) {
  if (!changes.length) return <span class="muted">{t("no_changes")}</span>;
  return (
    <ul class="changes">
      {changes.map((c, i) => (
        <li key={i} data-change={c.kind}>
          {changeText(c)}
        </li>
      ))}
    </ul>
  );
}
