// Vessel editor: particulars, the seating layout, the live chart and graphs, PDF, submit, history.
import { useEffect, useMemo, useRef, useState } from "preact/hooks";
import { api, ApiError, qs } from "../api";
import { ChangeList } from "../components/ChangeList";
import { ChartTable } from "../components/ChartTable";
import { Banner, Field, localNumberError, NumberInput, TextInput, type FieldErrors } from "../components/fields";
import { failureText, fieldErrorsOf } from "../fieldErrors";
import { Decisions, downloadSheet } from "../components/Decisions";
import { Graphs } from "../components/Graphs";
import { LayoutEditor, type EditRow } from "../components/LayoutEditor";
import { Routes } from "../components/Routes";
import { StatusBadge } from "../components/StatusBadge";
import { diffRevisions } from "../diff";
import { ssFromPosition } from "../geometry";
import { getLang, t, useLang, type MsgKey } from "../i18n";
import { linkClick, navigate, setDirty } from "../router";
import { formatDate } from "../time";
import type { Chart, Me, Page, Particulars, RevisionSummary, RevisionWithInputs, Submission, Vessel, Warning } from "../types";

interface Draft {
  name: string;
  registration_number: string;
  gross_tonnage: number | null;
  hull_type_note: string;
  particulars: { [K in keyof Particulars]: number | null };
  rows: EditRow[];
}

const EMPTY: Draft = {
  name: "",
  registration_number: "",
  gross_tonnage: null,
  hull_type_note: "",
  particulars: { lpp_m: null, beam_m: null, deadrise_deg: null, service_speed_kn: null, min_speed_kn: 5, lcg_ss: null },
  rows: [],
};

function withInputs(r: RevisionSummary): r is RevisionWithInputs {
  return r.particulars != null && r.seat_rows != null;
}

function fromVessel(v: Vessel): Draft {
  const r = v.current_revision;
  return {
    name: v.name,
    registration_number: v.registration_number ?? "",
    gross_tonnage: v.gross_tonnage,
    hull_type_note: v.hull_type_note ?? "",
    particulars: r ? { ...r.particulars } : { ...EMPTY.particulars },
    rows: (r?.seat_rows ?? []).map((row, i) => ({ key: i + 1, label: row.label, seats: row.seats, position: { ...row.position } })),
  };
}

function particularsBody(d: Draft) {
  return { ...d.particulars };
}

function rowsBody(d: Draft) {
  return d.rows.map((r) => ({ label: r.label, seats: r.seats, position: { ref: r.position.ref, value: r.position.value } }));
}

function body(d: Draft) {
  return {
    name: d.name,
    registration_number: d.registration_number.trim() || null,
    gross_tonnage: d.gross_tonnage,
    hull_type_note: d.hull_type_note.trim() || null,
    particulars: particularsBody(d),
    seat_rows: rowsBody(d),
  };
}

const PARTICULARS: { key: keyof Particulars; required: boolean }[] = [
  { key: "lpp_m", required: true },
  { key: "beam_m", required: true },
  { key: "deadrise_deg", required: true },
  { key: "service_speed_kn", required: true },
  { key: "min_speed_kn", required: true },
  { key: "lcg_ss", required: false },
];

/** Empty or non-numeric entries, found before anything is sent; ranges are the API's to judge. */
function localErrors(d: Draft): FieldErrors {
  const errs: FieldErrors = {};
  for (const { key, required } of PARTICULARS) {
    const e = localNumberError(d.particulars[key], required);
    if (e) errs[`particulars.${key}`] = e;
  }
  d.rows.forEach((r, i) => {
    const s = localNumberError(r.seats, true);
    if (s) errs[`seat_rows.${i}.seats`] = s;
    const p = localNumberError(r.position.value, true);
    if (p) errs[`seat_rows.${i}.position.value`] = p;
  });
  return errs;
}

function errorsFrom(e: ApiError): FieldErrors {
  return fieldErrorsOf(e);
}

function warningText(w: Warning): string {
  return getLang() === "ja" && w.message_ja ? w.message_ja : w.message;
}

/** A submitted revision is never changed, but it is no dead end: what its state means for the next edit. */
function revisionNote(status: Vessel["status"]): MsgKey {
  if (status === "submitted" || status === "approved" || status === "rejected") return `revision_note_${status}`;
  return "revision_note_other";
}

function warningsByField(ws: Warning[]): FieldErrors {
  const out: FieldErrors = {};
  for (const w of ws) out[w.field] = out[w.field] ? `${out[w.field]} / ${warningText(w)}` : warningText(w);
  return out;
}

// The service's default bands, for route periods before the live chart has answered.
const DEFAULT_BANDS_M = [0.5, 1, 1.5, 2];

const LIVE_DEBOUNCE_MS = 250;
const POLL_MS = 10_000;
// While a drag goes on the debounce would never settle; this many ms apart the chart updates anyway.
const LIVE_MAX_WAIT_MS = 600;

// A new vessel's editor is replaced by the saved vessel's at its own URL; the "saved" notice
// travels across that remount here.
let flash: string | null = null;

export function VesselEditor({ id, me }: { id: string | null; me: Me }) {
  useLang();
  const canEdit = canEditVessels(me);
  const [vessel, setVessel] = useState<Vessel | null>(null);
  const [etag, setEtag] = useState<string | null>(null);
  const [draft, setDraft] = useState<Draft>(EMPTY);
  const [loadError, setLoadError] = useState<ApiError | null>(null);
  const [saveErrors, setSaveErrors] = useState<FieldErrors>({});
  const [liveErrors, setLiveErrors] = useState<FieldErrors>({});
  const [warnings, setWarnings] = useState<Warning[]>([]);
  const [chart, setChart] = useState<Chart | null>(null);
  const [chartBusy, setChartBusy] = useState(false);
  const [selected, setSelected] = useState<number | null>(null);
  const [busy, setBusy] = useState(false);
  // The revision saved on this page. The undo history outlives a save (a mistaken save can be walked
  // back and saved again as a new revision), so while the page differs from it, an undo included, a note
  // says that the saved revision stays as it was.
  const [savedHere, setSavedHere] = useState<number | null>(null);
  const [notice, setNotice] = useState<{ kind: "success" | "error" | "info"; text: string } | null>(() => {
    const text = flash;
    flash = null;
    return text ? { kind: "success", text } : null;
  });
  const [conflict, setConflict] = useState(false);
  const [history, setHistory] = useState<RevisionWithInputs[]>([]);
  const [submissions, setSubmissions] = useState<Submission[]>([]);
  const [touched, setTouched] = useState<Set<string>>(new Set());
  const [showAll, setShowAll] = useState(false);

  const load = async () => {
    if (id === null) return;
    try {
      const res = await api.get<Vessel>(`/vessels/${id}`);
      setVessel(res.data);
      setEtag(res.etag);
      setDraft(fromVessel(res.data));
      setSaveErrors({});
      setConflict(false);
      setLoadError(null);
      loadHistory();
      loadSubmissions();
    } catch (e) {
      if (e instanceof ApiError) setLoadError(e);
    }
  };

  const loadHistory = async () => {
    if (id === null) return;
    try {
      // One request: the inputs come with the list, so the page's request count does not grow with revisions.
      const res = await api.get<Page<RevisionSummary>>(`/vessels/${id}/revisions${qs({ limit: 100, include: "inputs" })}`);
      setHistory(res.data.items.filter(withInputs).sort((a, b) => b.number - a.number));
    } catch {
      // history is secondary; the banner already says if the server is down
    }
  };

  const loadSubmissions = async () => {
    if (id === null) return;
    try {
      const res = await api.get<Page<Submission>>(`/submissions${qs({ vessel_id: id, limit: 100 })}`, { quiet: true });
      setSubmissions(res.data.items);
    } catch {
      // secondary, as the history
    }
  };

  useEffect(() => {
    setDirty(false);
    setSavedHere(null);
    void load();
    return () => setDirty(false);
  }, [id]);

  // A reviewer's decision shows up without a reload: poll the vessel's status and its submissions.
  const dirtyRef = useRef(false);
  const vesselRef = useRef<Vessel | null>(null);
  vesselRef.current = vessel;
  useEffect(() => {
    if (id === null) return;
    const timer = setInterval(async () => {
      if (document.hidden) return;
      try {
        const res = await api.get<Vessel>(`/vessels/${id}`, { quiet: true });
        const v = res.data;
        const old = vesselRef.current;
        if (!old || (old.status === v.status && JSON.stringify(old.approval) === JSON.stringify(v.approval))) return;
        void loadSubmissions();
        if (dirtyRef.current) {
          // Unsaved edits stay; the status and approval are the server's.
          const locked = v.current_revision?.locked ?? false;
          setVessel({ ...old, status: v.status, approval: v.approval, current_revision: old.current_revision && { ...old.current_revision, locked } });
        } else {
          setVessel(v);
          setEtag(res.etag);
          setDraft(fromVessel(v));
        }
      } catch {
        // the connection banner says if the server is gone
      }
    }, POLL_MS);
    return () => clearInterval(timer);
  }, [id]);

  const baseline = useMemo(() => JSON.stringify(body(vessel ? fromVessel(vessel) : EMPTY)), [vessel]);
  const dirty = JSON.stringify(body(draft)) !== baseline;
  dirtyRef.current = dirty;
  useEffect(() => setDirty(dirty && canEdit), [dirty, canEdit]);

  const local = localErrors(draft);
  const liveKey = JSON.stringify({ p: particularsBody(draft), r: rowsBody(draft) });
  const liveCtl = useRef<AbortController | null>(null);
  const lastLive = useRef(0);

  // The saved revision's chart read once (the server's cache answers it), so that the offline copies
  // (public/sw.js) hold it for the bridge at sea.
  useEffect(() => {
    if (id !== null) void api.get(`/vessels/${id}/chart`, { quiet: true }).catch(() => undefined);
  }, [id]);

  // Live chart: debounced, the previous call aborted, so dragging never queues stale answers.
  useEffect(() => {
    const localLive = Object.keys(local).some((k) => k.startsWith("particulars.") || k.startsWith("seat_rows."));
    if (localLive || draft.rows.length === 0) {
      setLiveErrors({});
      return;
    }
    const wait = Math.min(LIVE_DEBOUNCE_MS, Math.max(0, lastLive.current + LIVE_MAX_WAIT_MS - Date.now()));
    const timer = setTimeout(async () => {
      lastLive.current = Date.now();
      liveCtl.current?.abort();
      const ctl = new AbortController();
      liveCtl.current = ctl;
      setChartBusy(true);
      try {
        const res = await api.post<Chart>("/estimate/chart", { particulars: particularsBody(draft), seat_rows: rowsBody(draft) }, { signal: ctl.signal, quiet: true });
        setChart(res.data);
        setWarnings(res.data.warnings);
        setLiveErrors({});
      } catch (e) {
        if (e instanceof ApiError && e.kind === "invalid") setLiveErrors(errorsFrom(e));
        // No network (the bridge at sea): the saved revision's chart, from the offline copies (public/sw.js).
        else if (e instanceof ApiError && e.kind === "network" && id !== null && !dirtyRef.current) {
          const kept = await api.get<Chart>(`/vessels/${id}/chart`, { quiet: true }).catch(() => null);
          if (kept) {
            setChart(kept.data);
            setWarnings(kept.data.warnings);
          }
        }
      } finally {
        if (liveCtl.current === ctl) setChartBusy(false);
      }
    }, wait);
    return () => clearTimeout(timer);
  }, [liveKey]);

  // An empty field is not an error until the user has left it or tried to save (issue 13 item 7);
  // Something typed that is not a number is said at once.
  const shownLocal = Object.fromEntries(Object.entries(local).filter(([k, v]) => showAll || touched.has(k) || v !== t("required")));
  const errors: FieldErrors = { ...saveErrors, ...liveErrors, ...shownLocal };
  // The chart on screen is the last good one while an input is wrong: say so beside it.
  const chartStale = Boolean(chart) && Object.keys({ ...liveErrors, ...local }).some((k) => k.startsWith("particulars.") || k.startsWith("seat_rows."));
  const warningMap = warningsByField(warnings);

  const edit = (patch: Partial<Draft>) => {
    setDraft((d) => ({ ...d, ...patch }));
    setSaveErrors({});
    setNotice(null);
  };
  const editParticular = (key: keyof Particulars, value: number | null) => {
    // From the latest draft, not this render's: quick successive inputs must all land.
    setDraft((d) => ({ ...d, particulars: { ...d.particulars, [key]: value } }));
    setSaveErrors({});
    setNotice(null);
  };

  const save = async () => {
    setShowAll(true);
    if (!draft.name.trim()) {
      setSaveErrors({ name: t("required") });
      return;
    }
    if (Object.keys(local).length) {
      setNotice({ kind: "error", text: t("err_invalid") });
      return;
    }
    setBusy(true);
    try {
      const res = id === null ? await api.post<Vessel>("/vessels", body(draft)) : await api.patch<Vessel>(`/vessels/${id}`, body(draft), { ifMatch: etag });
      setVessel(res.data);
      setEtag(res.etag);
      setDraft(fromVessel(res.data));
      setDirty(false);
      setSavedHere(res.data.current_revision?.number ?? null);
      const saved = t("saved", { n: res.data.current_revision?.number ?? 1 });
      if (id === null) {
        flash = saved;
        navigate(`/vessels/${res.data.id}`, true);
      } else {
        setNotice({ kind: "success", text: saved });
        loadHistory();
      }
    } catch (e) {
      if (!(e instanceof ApiError)) throw e;
      if (e.status === 412) setConflict(true);
      else if (e.kind === "invalid") {
        setSaveErrors(errorsFrom(e));
        setNotice({ kind: "error", text: t("err_invalid") });
      } else setNotice({ kind: "error", text: failureText(e) });
    } finally {
      setBusy(false);
    }
  };

  // 承認を申請 opens a dialog with a comment for the reviewer (the API takes one), not a bare confirm().
  // On the page only while open (a closed dialog's text would still be the page's text).
  const submitDialog = useRef<HTMLDialogElement>(null);
  const [submitOpen, setSubmitOpen] = useState(false);
  const [submitComment, setSubmitComment] = useState("");
  const openSubmit = () => {
    setSubmitComment("");
    setSubmitOpen(true);
  };
  useEffect(() => {
    if (submitOpen && submitDialog.current && !submitDialog.current.open) submitDialog.current.showModal();
  }, [submitOpen]);
  const submit = async (e: Event) => {
    e.preventDefault();
    if (!vessel?.current_revision) return;
    setBusy(true);
    try {
      await api.post(`/vessels/${vessel.id}/submissions`, { comment: submitComment.trim() || null });
      submitDialog.current?.close();
      setNotice({ kind: "success", text: t("submitted_ok") });
      await load();
    } catch (e) {
      if (e instanceof ApiError) setNotice({ kind: "error", text: failureText(e) });
    } finally {
      setBusy(false);
    }
  };

  const downloadPdf = async (lang: "ja" | "en") => {
    if (!vessel) return;
    try {
      await downloadSheet(vessel.id, vessel.name, vessel.current_revision?.number ?? 1, lang);
    } catch (e) {
      if (e instanceof ApiError) setNotice({ kind: "error", text: failureText(e) });
    }
  };

  const withdraw = async (sub: Submission) => {
    if (!window.confirm(t("withdraw_confirm", { n: sub.revision }))) return;
    setBusy(true);
    try {
      await api.post(`/submissions/${sub.id}/withdraw`, {});
      setNotice({ kind: "success", text: t("withdrawn_ok") });
      await load();
    } catch (e) {
      if (e instanceof ApiError) setNotice({ kind: "error", text: failureText(e) });
    } finally {
      setBusy(false);
    }
  };

  if (loadError) return <Banner kind="error">{failureText(loadError)}</Banner>;
  if (id !== null && !vessel) return <p class="muted">{t("loading")}</p>;

  const p = draft.particulars;
  const lpp = p.lpp_m !== null && !Number.isNaN(p.lpp_m) ? p.lpp_m : null;
  const beam = p.beam_m !== null && !Number.isNaN(p.beam_m) ? p.beam_m : null;
  const rev = vessel?.current_revision ?? null;
  const graphParticulars: Particulars | null =
    Object.keys(local).some((k) => k.startsWith("particulars.")) || Object.keys(liveErrors).some((k) => k.startsWith("particulars.")) ? null : (p as Particulars);
  const graphRows = lpp
    ? draft.rows
        .filter((r) => r.position.value !== null && !Number.isNaN(r.position.value))
        .map((r) => ({ label: r.label, ss: ssFromPosition({ ref: r.position.ref, value: r.position.value! }, lpp) }))
        // A row off the hull is already flagged at its field; the graphs show the others.
        .filter((r) => r.ss >= 0 && r.ss <= 10)
    : [];
  // The comment of a rejection stays in view until a later submission replaces it.
  const latest = submissions[0];
  const latestRejection = vessel?.status === "rejected" && latest?.status === "rejected" ? latest : null;
  // A submitted revision is locked; a new one comes from editing, so only an unlocked saved one can go.
  const canSubmit = Boolean(vessel && !dirty && rev && !rev.locked);

  return (
    <div
      class="editor"
      onFocusOut={(e) => {
        const name = (e.target as HTMLInputElement | null)?.name;
        if (name && !touched.has(name)) setTouched((s) => new Set(s).add(name));
      }}
    >
      <header class="page-head">
        <h1>
          {vessel ? vessel.name : t("new_vessel")} {vessel && <StatusBadge status={vessel.status} />}
          {rev && (
            <span class="muted rev-no">
              {" "}
              {t("revision")} {rev.number}
            </span>
          )}
        </h1>
        <div class="actions">
          {dirty && canEdit && <span class="tag tag-unsaved">{t("unsaved")}</span>}
          {canEdit && (
            <button class="btn btn-primary" onClick={save} disabled={busy || (!dirty && id !== null)} data-testid="save">
              {busy ? t("saving") : t("save")}
            </button>
          )}
          {vessel && (
            <>
              <button class="btn" onClick={() => downloadPdf("ja")} disabled={dirty} title={dirty ? t("save_first") : undefined} data-testid="pdf-ja">
                {t("download_pdf_ja")}
              </button>
              <button class="btn" onClick={() => downloadPdf("en")} disabled={dirty} title={dirty ? t("save_first") : undefined} data-testid="pdf-en">
                {t("download_pdf_en")}
              </button>
            </>
          )}
          {vessel && rev && (
            <a class="btn" href={`/vessels/${vessel.id}/briefing`} onClick={linkClick} data-testid="briefing-link">
              {t("briefing_open_link")}
            </a>
          )}
          {vessel && (
            <a class="btn" href={`/vessels/${vessel.id}/recordings`} onClick={linkClick} data-testid="recordings-link">
              {t("rec_open_link")}
            </a>
          )}
          {vessel && canEdit && (
            <button class="btn" onClick={openSubmit} disabled={busy || !canSubmit} title={dirty ? t("save_first") : undefined} data-testid="submit" aria-haspopup="dialog">
              {t("submit")}
            </button>
          )}
          {vessel && canEdit && submitOpen && (
            <dialog ref={submitDialog} class="submit-dialog" aria-labelledby="submit-title" data-testid="submit-dialog" onClose={() => setSubmitOpen(false)}>
              <form onSubmit={(e) => void submit(e)}>
                <h2 id="submit-title">{t("submit_title", { n: vessel.current_revision?.number ?? 1 })}</h2>
                <p>{t("submit_confirm", { n: vessel.current_revision?.number ?? 1 })}</p>
                {latestRejection && (
                  <p class="muted" data-testid="submit-rejection">
                    {t("rejected_note", { n: latestRejection.revision, who: latestRejection.reviewed_by ?? "", when: formatDate(latestRejection.reviewed_at) })}
                    <strong class="quote">{latestRejection.review_comment}</strong>
                  </p>
                )}
                <Field field="submit_comment" label={t("submit_comment")}>
                  <textarea id="f-submit_comment" rows={4} value={submitComment} onInput={(e) => setSubmitComment((e.currentTarget as HTMLTextAreaElement).value)} aria-describedby="submit-comment-help" />
                </Field>
                <p class="muted" id="submit-comment-help">
                  {t("submit_comment_help")}
                </p>
                <div class="actions">
                  <button type="submit" class="btn btn-primary" disabled={busy} data-testid="submit-confirm">
                    {t("submit_send")}
                  </button>
                  <button type="button" class="btn" onClick={() => submitDialog.current?.close()} data-testid="submit-cancel">
                    {t("cancel")}
                  </button>
                </div>
              </form>
            </dialog>
          )}
        </div>
      </header>
      {conflict && (
        <Banner kind="error">
          {t("err_conflict")}{" "}
          <button class="btn" onClick={() => void load()} data-testid="reload">
            {t("reload")}
          </button>
        </Banner>
      )}
      {notice && (
        <Banner kind={notice.kind}>
          <span data-testid="editor-notice">{notice.text}</span>
        </Banner>
      )}
      {dirty && rev && savedHere === rev.number && (
        <Banner kind="info">
          <span data-testid="changed-since-save">{t("changed_since_save", { n: rev.number, next: rev.number + 1 })}</span>
        </Banner>
      )}
      {rev?.locked && canEdit && vessel && (
        <Banner kind="info">
          <span data-testid="revision-note" data-status={vessel.status}>
            {t(revisionNote(vessel.status), { n: rev.number, next: rev.number + 1 })}
          </span>
        </Banner>
      )}
      {latestRejection && (
        <Banner kind="warning">
          <span data-testid="rejection-comment">
            {t("rejected_note", { n: latestRejection.revision, who: latestRejection.reviewed_by ?? "", when: formatDate(latestRejection.reviewed_at) })}
            <strong class="quote">{latestRejection.review_comment}</strong>
          </span>
        </Banner>
      )}
      {vessel?.approval && (
        <p data-testid="approval-line">
          {t("approval_number")}: <strong data-testid="approval-number">{vessel.approval.number}</strong> <StatusBadge status={vessel.approval.status} />{" "}
          <span data-testid="approval-revision">{t("approval_of_revision", { n: vessel.approval.revision })}</span>
        </p>
      )}

      <section class="card">
        <h2>{t("vessel")}</h2>
        <div class="form-grid">
          <Field field="name" label={t("vessel_name")} error={errors.name}>
            <TextInput field="name" value={draft.name} onValue={(v) => edit({ name: v })} error={errors.name} disabled={!canEdit} required />
          </Field>
          <Field field="registration_number" label={t("registration_number")} error={errors.registration_number}>
            <TextInput field="registration_number" value={draft.registration_number} onValue={(v) => edit({ registration_number: v })} disabled={!canEdit} />
          </Field>
          <Field field="gross_tonnage" label={t("gross_tonnage")} error={errors.gross_tonnage}>
            <NumberInput field="gross_tonnage" value={draft.gross_tonnage} onValue={(v) => edit({ gross_tonnage: v })} disabled={!canEdit} error={errors.gross_tonnage} />
          </Field>
          <Field field="hull_type_note" label={t("hull_type_note")} error={errors.hull_type_note}>
            <TextInput field="hull_type_note" value={draft.hull_type_note} onValue={(v) => edit({ hull_type_note: v })} disabled={!canEdit} />
          </Field>
        </div>
        <h2>{t("particulars")}</h2>
        <div class="form-grid">
          {PARTICULARS.map(({ key }) => (
            <Field key={key} field={`particulars.${key}`} label={t(key as MsgKey)} error={errors[`particulars.${key}`]} warning={warningMap[`particulars.${key}`]}>
              <NumberInput field={`particulars.${key}`} value={p[key]} onValue={(v) => editParticular(key, v)} error={errors[`particulars.${key}`]} disabled={!canEdit} />
            </Field>
          ))}
        </div>
      </section>

      <section class="card">
        <h2>{t("layout_title")}</h2>
        <LayoutEditor
          lppM={lpp}
          beamM={beam}
          rows={draft.rows}
          onChange={(updater) => {
            setDraft((d) => ({ ...d, rows: updater(d.rows) }));
            setSaveErrors({});
            setNotice(null);
          }}
          selected={selected}
          onSelect={setSelected}
          errors={errors}
          readOnly={!canEdit}
          aside={
            <div class="live-chart" data-testid="live-chart">
              <h3>
                {t("live_chart")} {chartBusy && <span class="muted">{t("chart_updating")}</span>}
              </h3>
              {chartStale && (
                <div class="banner banner-error stale-note" role="status" data-testid="chart-stale">
                  {t("chart_stale")}
                </div>
              )}
              {chart && draft.rows.length ? (
                <div class={chartStale ? "stale" : ""}>
                  <ChartTable chart={chart} busy={chartBusy} />
                </div>
              ) : (
                <p class="muted" data-testid="chart-empty">
                  {t("chart_needs_input")}
                </p>
              )}
              {warnings.filter((w) => !w.field.startsWith("particulars.")).map((w, i) => (
                <div key={i} class="field-warning">
                  <span class="tag tag-warning">{t("warning")}</span> {warningText(w)}
                </div>
              ))}
            </div>
          }
        />
      </section>

      <section class="card">
        <h2>{t("graphs")}</h2>
        <Graphs particulars={graphParticulars} rows={graphRows} thresholdG={chart?.criterion.threshold_g ?? null} />
      </section>

      {vessel && rev && (
        <section class="card">
          <h2>{t("routes_title")}</h2>
          <Routes vesselId={String(vessel.id)} canEdit={canEdit} bands={chart?.bands_m ?? DEFAULT_BANDS_M} />
        </section>
      )}

      {vessel && (
        <section class="card">
          <h2>{t("decisions_title")}</h2>
          <Decisions
            vesselId={vessel.id}
            name={vessel.name}
            submissions={submissions}
            canWithdraw={canEdit}
            onWithdraw={(sub) => void withdraw(sub)}
            onError={(e) => setNotice({ kind: "error", text: failureText(e) })}
          />
        </section>
      )}

      {vessel && (
        <section class="card">
          <h2>{t("history")}</h2>
          <table class="list" data-testid="history">
            <thead>
              <tr>
                <th>{t("revision")}</th>
                <th>{t("created_at")}</th>
                <th>{t("changes")}</th>
              </tr>
            </thead>
            <tbody>
              {history.map((r, i) => {
                const prev = history[i + 1];
                return (
                  <tr key={r.number}>
                    <td>{r.number}</td>
                    <td>{formatDate(r.created_at)}</td>
                    <td>{prev ? <ChangeList changes={diffRevisions(prev, r)} /> : t("first_revision")}</td>
                  </tr>
                );
              })}
            </tbody>
          </table>
        </section>
      )}
    </div>
  );
}

export function canEditVessels(me: Me): boolean {
  return me.organisation.kind === "operator" && (me.role === "editor" || me.role === "org_admin");
}

export { formatDate };

