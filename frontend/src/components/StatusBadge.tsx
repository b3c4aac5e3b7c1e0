import { t, isMsgKey } from "../i18n";

// Status is always shown as a word; the colour only repeats it.
export function StatusBadge({ status }: { status: string }) {
  const key = `status_${status}`;
  return (
    <span class={`badge badge-${status}`} data-status={status}>
      {isMsgKey(key) ? t(key) : status}
    </span>
  );
}
