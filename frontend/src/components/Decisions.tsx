// Every decision on a vessel, for its operator: each submission with who reviewed it, when, the
// comment and the approval (number, status); every approved revision keeps its own printable PDF.
import { ApiError, qs, requestBlob } from "../api";
import { t } from "../i18n";
import type { Submission } from "../types";
import { formatDate } from "../time";
import { StatusBadge } from "./StatusBadge";

/** Downloads the sheet of one revision (the approved one keeps its number and status on the sheet). */
export async function downloadSheet(vesselId: string | number, name: string, revision: number, lang: "ja" | "en"): Promise<void> {
  const blob = await requestBlob(`/vessels/${vesselId}/chart.pdf${qs({ lang, revision })}`);
  const url = URL.createObjectURL(blob);
  const a = document.createElement("a");
  a.href = url;
  a.download = `${name}-rev${revision}-${lang}.pdf`;
  document.body.appendChild(a);
  a.click();
  a.remove();
  // The click has handed the blob to the download; free it once that has started.
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

export function SheetButtons({ vesselId, name, revision, onError, testid }: { vesselId: string | number; name: string; revision: number; onError: (e: ApiError) => void; testid: string }) {
  const get = (lang: "ja" | "en") => downloadSheet(vesselId, name, revision, lang).catch((e) => e instanceof ApiError && onError(e));
  return (
    <span class="sheet-buttons">
      <button class="btn btn-small" onClick={() => void get("ja")} data-testid={`${testid}-ja`} aria-label={t("sheet_pdf_label", { n: revision, lang: t("lang_ja") })}>
        {t("download_pdf_ja")}
      </button>{" "}
      <button class="btn btn-small" onClick={() => void get("en")} data-testid={`${testid}-en`} aria-label={t("sheet_pdf_label", { n: revision, lang: t("lang_en") })}>
        {t("download_pdf_en")}
      </button>
    </span>
  );
}

export function Decisions({
  vesselId,
  name,
  submissions,
  canWithdraw,
  onWithdraw,
  onError,
}: {
  vesselId: string | number;
  name: string;
  submissions: Submission[];
  canWithdraw: boolean;
  onWithdraw: (s: Submission) => void;
  onError: (e: ApiError) => void;
}) {
  if (!submissions.length) return <p class="muted" data-testid="no-decisions">{t("no_decisions")}</p>;
  return (
    <div class="table-scroll">
      <table class="list decisions" data-testid="decisions">
        <thead>
          <tr>
            <th scope="col">{t("revision")}</th>
            <th scope="col">{t("submitted_at")}</th>
            <th scope="col">{t("filter_status")}</th>
            <th scope="col">{t("reviewed_by")}</th>
            <th scope="col">{t("comment")}</th>
            <th scope="col">{t("approval_number")}</th>
            <th scope="col">{t("sheet")}</th>
          </tr>
        </thead>
        <tbody>
          {submissions.map((s) => (
            <tr key={s.id} data-revision={s.revision} data-status={s.status}>
              <td class="num">{s.revision}</td>
              <td>
                {formatDate(s.submitted_at)}
                <div class="muted small">{s.submitted_by}</div>
              </td>
              <td>
                <StatusBadge status={s.status} />
              </td>
              <td>
                {s.reviewed_by ?? "–"}
                {s.reviewed_at && <div class="muted small">{formatDate(s.reviewed_at)}</div>}
              </td>
              <td class="comment-cell" data-testid="decision-comment">
                {s.review_comment ?? (s.comment ? <span class="muted">{s.comment}</span> : "–")}
              </td>
              <td>
                {s.approval ? (
                  <>
                    <span data-testid="decision-approval">{s.approval.number}</span> <StatusBadge status={s.approval.status} />
                  </>
                ) : (
                  "–"
                )}
              </td>
              <td>
                {s.status === "approved" && <SheetButtons vesselId={vesselId} name={name} revision={s.revision} onError={onError} testid={`sheet-${s.revision}`} />}
                {s.status === "submitted" && canWithdraw && (
                  <button class="btn btn-small" onClick={() => onWithdraw(s)} data-testid="withdraw">
                    {t("withdraw")}
                  </button>
                )}
              </td>
            </tr>
          ))}
        </tbody>
      </table>
    </div>
  );
}
