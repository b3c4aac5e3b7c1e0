// Paging for long lists: previous / next and where we are ("1–50 of 230").
import { t } from "../i18n";

export function Pager({ total, limit, offset, onOffset, testid = "pager" }: { total: number; limit: number; offset: number; onOffset: (o: number) => void; testid?: string }) {
  if (total <= limit && offset === 0) return null;
  const from = total === 0 ? 0 : offset + 1;
  const to = Math.min(offset + limit, total);
  return (
    <nav class="pager" aria-label={t("pager_label")} data-testid={testid}>
      <button class="btn btn-small" disabled={offset === 0} onClick={() => onOffset(Math.max(0, offset - limit))} data-testid={`${testid}-prev`}>
        {t("pager_prev")}
      </button>
      <span class="pager-where" aria-live="polite" data-testid={`${testid}-where`}>
        {t("pager_where", { from, to, total })}
      </span>
      <button class="btn btn-small" disabled={to >= total} onClick={() => onOffset(offset + limit)} data-testid={`${testid}-next`}>
        {t("pager_next")}
      </button>
    </nav>
  );
}
