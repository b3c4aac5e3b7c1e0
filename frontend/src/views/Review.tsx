// JCI reviewer: the submission queue with filters, and one submission with its particulars, layout,
// chart and the difference from the last approved revision; approve or reject with a comment.
import { useEffect, useRef, useState } from "preact/hooks";
import { api, ApiError, qs } from "../api";
import { ChangeList } from "../components/ChangeList";
import { ChartDiff } from "../components/ChartDiff";
import { SheetButtons } from "../components/Decisions";
import { ChartTable } from "../components/ChartTable";
import { Banner, Field } from "../components/fields";
import { LayoutEditor } from "../components/LayoutEditor";
import { Pager } from "../components/Pager";
import { StatusBadge } from "../components/StatusBadge";
import { diffRevisions, PARTICULAR_FIELDS } from "../diff";
import { t, useLang, type MsgKey } from "../i18n";
import { linkClick } from "../router";
import type { Chart, Me, Page, Revision, Submission } from "../types";
import { formatDate } from "./VesselEditor";
import { failureText } from "../fieldErrors";
import { SubmissionRecordings } from "./Recordings";

const STATUSES = ["submitted", "approved", "rejected", "withdrawn"] as const;

const QUEUE_PAGE = 50;

export function ReviewQueue() {
  useLang();
  const [status, setStatus] = useState<string>("submitted");
  const [orgId, setOrgId] = useState("");
  const [vesselId, setVesselId] = useState("");
  const [offset, setOffset] = useState(0);
  const [search, setSearch] = useState("");
  const [items, setItems] = useState<Submission[] | null>(null);
  const [total, setTotal] = useState(0);
  const [error, setError] = useState<ApiError | null>(null);
  // Companies and vessels met so far, for the filter menus (the queue is the reviewer's view of them).
  const [orgs, setOrgs] = useState<Map<string, string>>(new Map());
  const [vessels, setVessels] = useState<Map<string, string>>(new Map());

  useEffect(() => {
    setItems(null);
    api
      .get<Page<Submission>>(`/submissions${qs({ status: status || null, organisation_id: orgId || null, vessel_id: vesselId || null, limit: QUEUE_PAGE, offset })}`)
      .then((r) => {
        setItems(r.data.items);
        setTotal(r.data.total);
        setOrgs((m) => new Map([...m, ...r.data.items.map((x) => [String(x.organisation.id), x.organisation.name] as [string, string])]));
        setVessels((m) => new Map([...m, ...r.data.items.map((x) => [String(x.vessel_id), x.vessel_name] as [string, string])]));
      })
      .catch((e) => e instanceof ApiError && setError(e));
  }, [status, orgId, vesselId, offset]);

  const q = search.trim().toLowerCase();
  const shown = (items ?? []).filter((s) => !q || s.vessel_name.toLowerCase().includes(q) || s.organisation.name.toLowerCase().includes(q));
  const pick = (f: (v: string) => void) => (e: Event) => {
    f((e.currentTarget as HTMLSelectElement).value);
    setOffset(0);
  };

  return (
    <div>
      <header class="page-head">
        <h1>{t("review_title")}</h1>
      </header>
      <div class="filters">
        <label>
          {t("filter_status")}{" "}
          <select value={status} onChange={pick(setStatus)} data-testid="filter-status">
            <option value="">{t("all")}</option>
            {STATUSES.map((s) => (
              <option key={s} value={s}>
                {t(`status_${s}` as MsgKey)}
              </option>
            ))}
          </select>
        </label>
        <label>
          {t("filter_org")}{" "}
          <select value={orgId} onChange={pick(setOrgId)} data-testid="filter-org">
            <option value="">{t("all")}</option>
            {[...orgs].map(([id, name]) => (
              <option key={id} value={id}>
                {name}
              </option>
            ))}
          </select>
        </label>
        <label>
          {t("filter_vessel")}{" "}
          <select value={vesselId} onChange={pick(setVesselId)} data-testid="filter-vessel">
            <option value="">{t("all")}</option>
            {[...vessels].map(([id, name]) => (
              <option key={id} value={id}>
                {name}
              </option>
            ))}
          </select>
        </label>
        <label>
          {t("filter_search")}{" "}
          <input type="search" value={search} onInput={(e) => setSearch((e.currentTarget as HTMLInputElement).value)} data-testid="filter-search" />
        </label>
      </div>
      {error && <Banner kind="error">{failureText(error)}</Banner>}
      {items === null && !error && <p class="muted">{t("loading")}</p>}
      {items && shown.length === 0 && <p class="muted">{t("no_submissions")}</p>}
      {shown.length > 0 && (
        <div class="table-scroll">
        <table class="list" data-testid="queue">
          <thead>
            <tr>
              <th>{t("vessel_name")}</th>
              <th>{t("organisation")}</th>
              <th>{t("revision")}</th>
              <th>{t("submitted_at")}</th>
              <th>{t("filter_status")}</th>
              <th />
            </tr>
          </thead>
          <tbody>
            {shown.map((s) => (
              <tr key={s.id} data-vessel={s.vessel_name}>
                <td>{s.vessel_name}</td>
                <td>{s.organisation.name}</td>
                <td class="num">{s.revision}</td>
                <td>{formatDate(s.submitted_at)}</td>
                <td>
                  <StatusBadge status={s.status} />
                </td>
                <td>
                  <a class="btn btn-small" href={`/review/${s.id}`} onClick={linkClick}>
                    {t("open")}
                  </a>
                </td>
              </tr>
            ))}
          </tbody>
        </table>
        </div>
      )}
      <Pager total={total} limit={QUEUE_PAGE} offset={offset} onOffset={setOffset} testid="queue-pager" />
    </div>
  );
}

function rowsOf(r: Revision) {
  return r.seat_rows.map((row, i) => ({ key: i + 1, label: row.label, seats: row.seats, position: { ...row.position } }));
}

export function SubmissionView({ id, me }: { id: string; me: Me }) {
  useLang();
  const [sub, setSub] = useState<Submission | null>(null);
  const [rev, setRev] = useState<Revision | null>(null);
  const [approved, setApproved] = useState<Revision | null | undefined>(undefined);
  const [chart, setChart] = useState<Chart | null>(null);
  const [approvedChart, setApprovedChart] = useState<Chart | null>(null);
  const [comment, setComment] = useState("");
  const [error, setError] = useState<string | null>(null);
  const [busy, setBusy] = useState(false);
  const [reason, setReason] = useState("");
  // The outcome of a click, shown where the reviewer clicked (by the buttons) and focused there.
  const [outcome, setOutcome] = useState<{ kind: "success" | "error"; text: string; at: "decide" | "revoke" } | null>(null);
  const [commentError, setCommentError] = useState<string | undefined>(undefined);
  const [reasonError, setReasonError] = useState<string | undefined>(undefined);
  const outcomeRef = useRef<HTMLDivElement>(null);
  useEffect(() => {
    if (outcome) outcomeRef.current?.focus();
  }, [outcome]);
  // A resubmission: the last rejection before this revision, and the revision the changes are against
  // when no earlier revision is approved (the previous submission's).
  const [lastRejection, setLastRejection] = useState<Submission | null>(null);
  const [baseSub, setBaseSub] = useState<Submission | null>(null);

  const load = async () => {
    try {
      const s = (await api.get<Submission>(`/submissions/${id}`)).data;
      setSub(s);
      const [r, c, hist] = await Promise.all([
        api.get<Revision>(`/vessels/${s.vessel_id}/revisions/${s.revision}`),
        api.get<Chart>(`/vessels/${s.vessel_id}/chart${qs({ revision: s.revision })}`),
        api.get<Page<Submission>>(`/submissions${qs({ vessel_id: s.vessel_id, limit: 100 })}`),
      ]);
      setRev(r.data);
      setChart(c.data);
      const earlier = hist.data.items.filter((x) => x.revision < s.revision).sort((a, b) => b.revision - a.revision || b.submitted_at.localeCompare(a.submitted_at));
      setLastRejection(earlier.find((x) => x.status === "rejected") ?? null);
      // The last approved revision before this one, whatever its approval's later fate; else the
      // previous submission's revision (a resubmission after a rejection or a withdrawal).
      const prior = earlier.find((x) => x.status === "approved") ?? earlier[0];
      setBaseSub(prior ?? null);
      if (prior) {
        const [pr, pc] = await Promise.all([
          api.get<Revision>(`/vessels/${s.vessel_id}/revisions/${prior.revision}`),
          api.get<Chart>(`/vessels/${s.vessel_id}/chart${qs({ revision: prior.revision })}`),
        ]);
        setApprovedChart(pc.data);
        setApproved(pr.data);
      } else setApproved(null);
    } catch (e) {
      if (e instanceof ApiError) setError(failureText(e));
    }
  };

  useEffect(() => {
    void load();
  }, [id]);

  // Another reviewer's decision or a revocation shows without a reload.
  useEffect(() => {
    const timer = setInterval(() => {
      if (document.hidden) return;
      api
        .get<Submission>(`/submissions/${id}`, { quiet: true })
        .then((r) => setSub((old) => (old && JSON.stringify(old) === JSON.stringify(r.data) ? old : r.data)))
        .catch(() => undefined);
    }, 10_000);
    return () => clearInterval(timer);
  }, [id]);

  const decide = async (action: "approve" | "reject") => {
    if (action === "reject" && !comment.trim()) {
      // Refused at the comment field, where the reviewer has to type.
      setCommentError(t("reject_needs_comment"));
      document.getElementById("f-comment")?.focus();
      return;
    }
    setCommentError(undefined);
    setBusy(true);
    setError(null);
    try {
      const res = await api.post<Submission>(`/submissions/${id}/${action}`, { comment: comment.trim() || null });
      setSub(res.data);
      const number = res.data.approval?.number;
      setOutcome({
        kind: "success",
        at: "decide",
        text: action === "approve" && number ? t("approved_outcome", { n: res.data.revision, number }) : t("rejected_outcome", { n: res.data.revision }),
      });
    } catch (e) {
      if (e instanceof ApiError) setOutcome({ kind: "error", at: "decide", text: failureText(e) });
    } finally {
      setBusy(false);
    }
  };

  const revoke = async () => {
    if (!sub?.approval) return;
    if (!reason.trim()) {
      setReasonError(t("revoke_needs_reason"));
      document.getElementById("f-reason")?.focus();
      return;
    }
    setReasonError(undefined);
    if (!window.confirm(t("revoke_approval_confirm", { number: sub.approval.number }))) return;
    setBusy(true);
    setError(null);
    try {
      await api.post(`/approvals/${encodeURIComponent(sub.approval.number)}/revoke`, { reason: reason.trim() });
      setSub((await api.get<Submission>(`/submissions/${id}`)).data);
      setOutcome({ kind: "success", at: "revoke", text: t("revoked_outcome", { number: sub.approval.number }) });
    } catch (e) {
      if (e instanceof ApiError) setOutcome({ kind: "error", at: "revoke", text: failureText(e) });
    } finally {
      setBusy(false);
    }
  };

  const outcomeAt = (at: "decide" | "revoke") =>
    outcome?.at === at && (
      <div
        ref={outcomeRef}
        tabIndex={-1}
        class={`banner banner-${outcome.kind} decision-outcome`}
        role={outcome.kind === "error" ? "alert" : "status"}
        data-testid="decision-outcome"
        data-kind={outcome.kind}
      >
        {outcome.text}
      </div>
    );

  if (!sub) return error ? <Banner kind="error">{error}</Banner> : <p class="muted">{t("loading")}</p>;
  const canDecide = me.role === "reviewer" && sub.status === "submitted";
  return (
    <div>
      <header class="page-head">
        <h1>
          {t("submission")}: {sub.vessel_name} <span class="muted">{t("revision")} {sub.revision}</span>{" "}
          {/* An approval revoked or superseded later is what the sheet is now, not "approved". */}
          <StatusBadge status={sub.approval && sub.approval.status !== "valid" ? sub.approval.status : sub.status} />
        </h1>
        <a class="btn" href="/review" onClick={linkClick}>
          {t("back")}
        </a>
      </header>
      {error && <Banner kind="error">{error}</Banner>}
      <p>
        {t("organisation")}: {sub.organisation.name} · {t("submitted_at")}: {formatDate(sub.submitted_at)} ({sub.submitted_by})
        {sub.approval && (
          <>
            {" "}
            · {t("approval_number")}: <strong data-testid="approval-number">{sub.approval.number}</strong> <StatusBadge status={sub.approval.status} />
          </>
        )}
      </p>
      {(sub.comment || lastRejection) && (
        <section class="card resubmission" data-testid="submission-context">
          {lastRejection && (
            <p data-testid="last-rejection">
              <strong>{t("last_rejection", { n: lastRejection.revision, who: lastRejection.reviewed_by ?? "–", when: formatDate(lastRejection.reviewed_at) })}</strong>{" "}
              {lastRejection.review_comment}
            </p>
          )}
          {sub.comment && (
            <p data-testid="submitter-comment">
              <strong>{t("submitter_comment", { who: sub.submitted_by })}</strong> {sub.comment}
            </p>
          )}
        </section>
      )}
      <section class="card" data-testid="submitted-sheet">
        <h2>{t("submitted_sheet")}</h2>
        <SheetButtons vesselId={sub.vessel_id} name={sub.vessel_name} revision={sub.revision} onError={(e) => setError(failureText(e))} testid="sub-pdf" />
        <span class="muted small"> {t("chart_digest")}: {sub.chart_digest.slice(0, 12)}</span>
      </section>
      {rev && (
        <section class="card">
          <h2>{t("particulars")}</h2>
          <table class="list particulars">
            <thead>
              <tr>
                <th />
                <th>{t("this_revision")}</th>
                {approved && <th>{baseSub && baseSub.status !== "approved" ? t("revision_n", { n: baseSub.revision }) : t("approved_revision")}</th>}
              </tr>
            </thead>
            <tbody>
              {PARTICULAR_FIELDS.map((f) => (
                <tr key={f}>
                  <th>{t(f as MsgKey)}</th>
                  <td class="num">{rev.particulars[f] ?? "–"}</td>
                  {approved && <td class={`num muted${approved.particulars[f] !== rev.particulars[f] ? " changed" : ""}`}>{approved.particulars[f] ?? "–"}</td>}
                </tr>
              ))}
            </tbody>
          </table>
        </section>
      )}
      {rev && (
        <section class="card">
          <h2>{t("layout_title")}</h2>
          <LayoutEditor
            lppM={rev.particulars.lpp_m}
            beamM={rev.particulars.beam_m}
            rows={rowsOf(rev)}
            selected={null}
            readOnly
            ghostSs={approved ? approved.seat_rows.map((r) => r.ss) : undefined}
            aside={chart && <ChartTable chart={chart} />}
          />
        </section>
      )}
      <SubmissionRecordings submissionId={sub.id} />
      <section class="card" data-testid="diff">
        <h2>{baseSub && baseSub.status !== "approved" ? t("diff_title_previous") : t("diff_title")}</h2>
        {approved && baseSub && baseSub.status !== "approved" && (
          <p data-testid="diff-base">{t("diff_against_previous", { n: baseSub.revision, status: t(`status_${baseSub.status}` as MsgKey) })}</p>
        )}
        {approved === undefined ? (
          <p class="muted">{t("loading")}</p>
        ) : approved === null ? (
          <p class="muted">{t("no_previous_approval")}</p>
        ) : (
          rev && (
            <div class="diff-grid">
              <div>
                <h3>{t("inputs_diff_title")}</h3>
                <ChangeList changes={diffRevisions(approved, rev)} />
              </div>
              {approvedChart && chart && <ChartDiff before={approvedChart} after={chart} />}
            </div>
          )
        )}
      </section>
      {(canDecide || outcome?.at === "decide") && (
        <section class="card" data-testid="decision">
          {outcomeAt("decide")}
          {canDecide && (
            <>
          <Field field="comment" label={t("comment")} error={commentError}>
            <textarea
              id="f-comment"
              rows={3}
              value={comment}
              aria-invalid={commentError ? "true" : undefined}
              aria-describedby={commentError ? "f-comment-error" : undefined}
              onInput={(e) => {
                setComment((e.currentTarget as HTMLTextAreaElement).value);
                setCommentError(undefined);
              }}
            />
          </Field>
          <div class="actions">
            <button class="btn btn-primary" disabled={busy} onClick={() => decide("approve")} data-testid="approve">
              {t("approve")}
            </button>
            <button class="btn btn-danger" disabled={busy} onClick={() => decide("reject")} data-testid="reject">
              {t("reject")}
            </button>
          </div>
            </>
          )}
        </section>
      )}
      {outcomeAt("revoke")}
      {me.role === "reviewer" && sub.approval?.status === "valid" && (
        <section class="card">
          <Field field="reason" label={t("revoke_reason")} error={reasonError}>
            <textarea
              id="f-reason"
              rows={2}
              value={reason}
              aria-invalid={reasonError ? "true" : undefined}
              onInput={(e) => {
                setReason((e.currentTarget as HTMLTextAreaElement).value);
                setReasonError(undefined);
              }}
            />
          </Field>
          <button class="btn btn-danger" disabled={busy} onClick={revoke} data-testid="revoke">
            {t("revoke_approval")}
          </button>
        </section>
      )}
      {sub.review_comment && (
        <p data-testid="review-comment">
          {t("comment")} ({sub.reviewed_by}): {sub.review_comment}
        </p>
      )}
    </div>
  );
}
