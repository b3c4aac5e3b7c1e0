// Recordings as evidence (issue 15): upload with progress, the per-vessel evidence summary, one
// recording's page (verdict, legs measured against predicted, time series, amplitude histogram), and
// the list shown to the reviewer with a submission.
import type Plotly from "plotly.js-basic-dist-min";
import { useEffect, useState } from "preact/hooks";
import { api, ApiError, uploadForm } from "../api";
import { usePlot } from "../components/Graphs";
import { Banner, Field, FilePick } from "../components/fields";
import { downloadText, recordingSampleCsv } from "../samples";
import { fieldErrorText } from "../fieldErrors";
import { getLang, isMsgKey, t, useLang, type MsgKey } from "../i18n";
import { flagText } from "../risk";
import { linkClick, navigate } from "../router";
import type { components } from "../api.gen";
import type { EvidenceStation, Me, Page, RecordingDetail, RecordingSummary, Revision, Submission } from "../types";

type Schemas = components["schemas"];
import { canEditVessels, formatDate } from "./VesselEditor";

type LegResult = Schemas["LegResultOut"];
type Results = Schemas["RecordingResultsOut"];
type Recording = RecordingDetail;
type Station = EvidenceStation;

/** Plotly reads pseudo-HTML in names and titles: user text (file names, seat labels) goes in escaped. */
export function plotText(s: string): string {
  return s.replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
}

const g2 = (v: number | null | undefined) => (v === null || v === undefined ? "–" : v.toFixed(2));
const getLangSeparator = () => (getLang() === "ja" ? "、" : ", ");

/** The one-line verdict of a leg, in the user's language (the API's verdict is the English one). */
export function verdictText(leg: { speed_kn: number | null; down: { max_1000_g: number | null }; prediction?: LegResult["prediction"]; predicted?: { down_max_1000_g: number } | null }, hs: number | null, missing?: LegResult["prediction_missing"]): string {
  const predicted = leg.prediction?.down.max_1000_g ?? leg.predicted?.down_max_1000_g ?? null;
  const speed = leg.speed_kn === null ? "?" : leg.speed_kn.toFixed(0);
  if (predicted !== null && hs !== null)
    return t("rec_verdict", { measured: g2(leg.down.max_1000_g), predicted: g2(predicted), speed, hs: String(hs) });
  const why = missing === "too_few_encounters" ? t("rec_why_few") : leg.speed_kn === null ? t("rec_why_speed") : t("rec_why_hs");
  return t("rec_verdict_measured", { measured: g2(leg.down.max_1000_g), speed, why });
}

/** A code the API sends (format, axes, time base) by its message key; the code itself if there is none. */
function named(prefix: string, code: string): string {
  const key = `${prefix}_${code.replace(/-/g, "_")}`;
  return isMsgKey(key) ? t(key) : code;
}

const FILE_LIMIT_MIB = 64;

/** A failure in the user's language: the server's `detail` is English words, so it is not shown here;
 * `conflict` names what this screen's conflicts mean. */
function recordingFailure(e: ApiError, conflict?: MsgKey): string {
  if (e.kind === "conflict" && conflict) return t(conflict);
  if (e.status === 413) return t("rec_body_too_large", { max_mib: FILE_LIMIT_MIB });
  const kinds: Partial<Record<ApiError["kind"], MsgKey>> = {
    network: "err_network", server: "err_server", forbidden: "err_forbidden", not_found: "err_not_found",
    auth: "err_session", conflict: "err_conflict", invalid: "err_invalid",
  };
  const key = kinds[e.kind];
  return t(key ?? "err_server");
}

const FORM_FIELDS = ["seat_row", "speed_kn", "hs_m", "t1_s", "heading_deg"];

function RefusedFile({ error }: { error: ApiError }) {
  // Errors of the form's own fields are shown under them; the banner says what is wrong with the file.
  const fields = error.fieldErrors.filter((f) => !FORM_FIELDS.includes(f.field));
  if (error.kind !== "invalid" || !fields.length)
    return <Banner kind="error">{error.kind === "invalid" ? t("err_invalid") : recordingFailure(error)}</Banner>;
  return (
    <Banner kind="error">
      <span data-testid="upload-error">
        {t("rec_file_refused")}{" "}
        {fields.map((f) => (
          <span key={f.field} data-code={f.code ?? ""}>
            {fieldErrorText(f)}
          </span>
        ))}
      </span>
    </Banner>
  );
}

function Upload({ vesselId, rows }: { vesselId: string; rows: { label: string; ss: number }[] }) {
  useLang();
  const [file, setFile] = useState<File | null>(null);
  const [seatRow, setSeatRow] = useState(rows[0]?.label ?? "");
  const [values, setValues] = useState({ speed_kn: "", hs_m: "", t1_s: "", heading_deg: "" });
  const [progress, setProgress] = useState<number | null>(null);
  const [error, setError] = useState<ApiError | null>(null);

  const send = async () => {
    if (!file) return;
    if (file.size > FILE_LIMIT_MIB * 2 ** 20) {
      // not sent at all: the server would refuse it after the whole upload
      setError(new ApiError("other", 413, null));
      return;
    }
    const form = new FormData();
    form.append("file", file);
    form.append("seat_row", seatRow);
    for (const [k, v] of Object.entries(values)) if (v.trim()) form.append(k, v.trim());
    setError(null);
    setProgress(0);
    try {
      const res = await uploadForm<Recording>(`/vessels/${vesselId}/recordings`, form, setProgress);
      navigate(`/vessels/${vesselId}/recordings/${res.data.id}`);
    } catch (e) {
      if (e instanceof ApiError) setError(e);
      setProgress(null);
    }
  };

  const fieldError = (key: string) => {
    const found = error?.fieldErrors.find((f) => f.field === key);
    return found ? fieldErrorText(found) : undefined;
  };
  const number = (key: keyof typeof values, label: string) => (
    <Field field={key} label={label} error={fieldError(key)}>
      <input id={`f-${key}`} inputMode="decimal" value={values[key]} onInput={(e) => setValues({ ...values, [key]: (e.currentTarget as HTMLInputElement).value })} />
    </Field>
  );
  const sending = progress !== null;
  return (
    <section class="card" data-testid="recording-upload">
      <h2>{t("rec_upload_title")}</h2>
      <p class="muted">
        {t("rec_upload_help")}{" "}
        <button class="btn" type="button" onClick={() => downloadText("recording-sample.csv", recordingSampleCsv())} data-testid="recording-sample">
          {t("rec_sample")}
        </button>
      </p>
      {error && <RefusedFile error={error} />}
      <div class="form-grid">
        <Field field="file" label={t("rec_file")}>
          <FilePick id="f-file" accept=".csv,.zip,.txt" file={file} onFile={setFile} testid="recording-file" />
        </Field>
        <Field field="seat_row" label={t("rec_seat_row")} error={fieldError("seat_row")}>
          <select id="f-seat_row" value={seatRow} onChange={(e) => setSeatRow((e.currentTarget as HTMLSelectElement).value)}>
            {rows.map((r) => (
              <option key={r.label} value={r.label}>
                {r.label} (ss {r.ss.toFixed(2)})
              </option>
            ))}
          </select>
        </Field>
        {number("speed_kn", t("rec_speed_kn"))}
        {number("hs_m", t("rec_hs_m"))}
        {number("t1_s", t("rec_t1_s"))}
        {number("heading_deg", t("rec_heading_deg"))}
      </div>
      <div class="actions">
        <button class="btn btn-primary" disabled={!file || sending} onClick={send} data-testid="recording-send">
          {t("rec_upload")}
        </button>
        {sending && (
          <span data-testid="upload-progress">
            <progress max={1} value={progress ?? 0} />{" "}
            {progress !== null && progress < 1 ? t("rec_uploading", { pct: Math.round(progress * 100) }) : t("rec_analysing")}
          </span>
        )}
      </div>
    </section>
  );
}

export function VesselRecordings({ vesselId, me }: { vesselId: string; me: Me }) {
  useLang();
  const [rows, setRows] = useState<{ label: string; ss: number }[] | null>(null);
  const [name, setName] = useState("");
  const [list, setList] = useState<RecordingSummary[] | null>(null);
  const [stations, setStations] = useState<Station[]>([]);
  const [error, setError] = useState<string | null>(null);

  useEffect(() => {
    Promise.all([
      api.get<{ name: string; current_revision: Revision | null }>(`/vessels/${vesselId}`),
      api.get<Page<RecordingSummary>>(`/vessels/${vesselId}/recordings?limit=200`),
      api.get<{ stations: Station[] }>(`/vessels/${vesselId}/recordings/summary`),
    ])
      .then(([v, l, s]) => {
        setName(v.data.name);
        setRows((v.data.current_revision?.seat_rows ?? []).map((r) => ({ label: r.label, ss: r.ss })));
        setList(l.data.items);
        setStations(s.data.stations);
      })
      .catch((e) => e instanceof ApiError && setError(recordingFailure(e)));
  }, [vesselId]);

  return (
    <div>
      <header class="page-head">
        <h1>
          {t("rec_title")}: {name}
        </h1>
        <a class="btn" href={`/vessels/${vesselId}`} onClick={linkClick}>
          {t("back")}
        </a>
      </header>
      {error && <Banner kind="error">{error}</Banner>}
      {rows && canEditVessels(me) && <Upload vesselId={vesselId} rows={rows} />}
      <section class="card" data-testid="evidence-summary">
        <h2>{t("rec_summary")}</h2>
        {stations.length === 0 ? (
          <p class="muted">{t("rec_none")}</p>
        ) : (
          <table class="list">
            <thead>
              <tr>
                <th>{t("rec_station")}</th>
                <th>{t("rec_seat_row")}</th>
                <th>{t("rec_encounters")}</th>
                <th>{t("rec_beyond_1g")}</th>
                <th>{t("rec_ratio_max")}</th>
                <th>{t("rec_ratio_mean")}</th>
                <th>{t("rec_above")}</th>
              </tr>
            </thead>
            <tbody>
              {stations.map((s) => (
                <tr key={s.ss}>
                  <td class="num">{s.ss.toFixed(2)}</td>
                  <td>{s.seat_rows.join(", ")}</td>
                  <td class="num">{s.encounters}</td>
                  <td class="num">
                    {s.beyond_1g_count} ({g2(s.beyond_1g_per_minute)} {t("rec_per_minute")})
                  </td>
                  <td class="num">{g2(s.ratio_max_1000_max)}</td>
                  <td class="num">{g2(s.ratio_max_1000_mean)}</td>
                  <td class={`num${s.legs_above_prediction ? " changed" : ""}`}>{s.legs_above_prediction}</td>
                </tr>
              ))}
            </tbody>
          </table>
        )}
      </section>
      <section class="card">
        <h2>{t("rec_list")}</h2>
        {list && list.length === 0 && <p class="muted">{t("rec_none")}</p>}
        <RecordingList items={list ?? []} />
      </section>
    </div>
  );
}

function RecordingList({ items }: { items: RecordingSummary[] }) {
  return (
    <ul class="recordings" data-testid="recording-list">
      {items.map((r) => (
        <li key={r.id}>
          <a href={`/vessels/${r.vessel_id}/recordings/${r.id}`} onClick={linkClick} data-testid="recording-link">
            {r.filename}
          </a>{" "}
          <span class="muted">
            {r.seat_row ?? `ss ${r.ss}`} · {formatDate(r.created_at)} · {r.encounters} {t("rec_encounters")}
          </span>
          <ul>
            {r.legs.map((leg) => (
              <li key={leg.index} data-testid="recording-verdict">
                {verdictText(leg, r.hs_m)}
              </li>
            ))}
          </ul>
        </li>
      ))}
    </ul>
  );
}

const BLUE = "#1f77b4";
const RED = "#d62728";

/** What was done to the file's time stamps before the analysis, in the user's language. */
function Repairs({ results }: { results: Results }) {
  const repairs = results.recording.repairs;
  if (!repairs) return null;
  const lines: string[] = [];
  if (repairs.duplicate_times_removed) lines.push(t("rec_repair_duplicates", { n: repairs.duplicate_times_removed }));
  if (repairs.gaps_filled) lines.push(t("rec_repair_filled", { n: repairs.gaps_filled, s: String(repairs.longest_gap_filled_s ?? "") }));
  for (const gap of repairs.gaps_split) lines.push(t("rec_repair_split", { gap: String(gap.gap_s), after: String(gap.after_s) }));
  for (const [start, end] of repairs.left_out_s) lines.push(t("rec_repair_left_out", { start: String(Math.round(start)), end: String(Math.round(end)) }));
  if (!lines.length) return null;
  return (
    <p class="muted" data-testid="recording-repairs">
      {t("rec_repairs")}: {lines.join(getLangSeparator())}
    </p>
  );
}

function Series({ results }: { results: Results }) {
  const [failed, setFailed] = useState(false);
  const data: Partial<Plotly.PlotData>[] = [
    { x: results.series.t_s, y: results.series.a_g, type: "scatter", mode: "lines", line: { color: BLUE, width: 1 }, name: plotText(t("rec_measured")) },
    { x: [results.series.t_s[0], results.series.t_s[results.series.t_s.length - 1]], y: [-1, -1], type: "scatter", mode: "lines", line: { color: RED, dash: "dot" }, name: "−1 G" },
  ];
  const ref = usePlot(data, { margin: { t: 10, r: 10, b: 40, l: 50 }, height: 260, xaxis: { title: { text: t("rec_time_s") } }, yaxis: { title: { text: t("rec_accel_g") } }, showlegend: false }, setFailed);
  return <div>{failed ? <p class="muted">{t("err_network")}</p> : <div ref={ref} data-testid="recording-series" />}</div>;
}

function Histogram({ leg }: { leg: LegResult }) {
  const [failed, setFailed] = useState(false);
  const h = leg.histogram_down;
  const mids = h ? h.edges_g.slice(0, -1).map((e, i) => (e + h.edges_g[i + 1]) / 2) : [];
  const data: Partial<Plotly.PlotData>[] | null = h
    ? [
        { x: mids, y: h.counts, type: "bar", marker: { color: BLUE }, name: plotText(t("rec_measured")) },
        { x: mids, y: h.rayleigh_counts, type: "scatter", mode: "lines", line: { color: RED }, name: plotText(t("rec_rayleigh")) },
      ]
    : null;
  const ref = usePlot(data, { margin: { t: 10, r: 10, b: 40, l: 50 }, height: 240, bargap: 0.05, xaxis: { title: { text: t("rec_amplitude_g") } }, yaxis: { title: { text: t("rec_count") } }, legend: { orientation: "h" } }, setFailed);
  return failed ? <p class="muted">{t("err_network")}</p> : <div ref={ref} data-testid="recording-histogram" />;
}

export function RecordingView({ vesselId, recordingId, me }: { vesselId: string; recordingId: string; me: Me }) {
  const lang = useLang();
  const [rec, setRec] = useState<Recording | null>(null);
  const [open, setOpen] = useState<Submission | null>(null);
  const [error, setError] = useState<string | null>(null);
  const base = `/vessels/${vesselId}/recordings/${recordingId}`;
  const load = () =>
    api
      .get<Recording>(base)
      .then((r) => setRec(r.data))
      .catch((e) => e instanceof ApiError && setError(recordingFailure(e)));
  useEffect(() => {
    void load();
    if (canEditVessels(me))
      api
        .get<Page<Submission>>(`/submissions?vessel_id=${vesselId}&status=submitted`)
        .then((r) => setOpen(r.data.items[0] ?? null))
        .catch(() => undefined);
  }, [recordingId]);

  const attach = async () => {
    if (!open) return;
    setError(null);
    try {
      await api.post(`/submissions/${open.id}/recordings`, { recording_id: recordingId });
      await load();
    } catch (e) {
      if (e instanceof ApiError) setError(recordingFailure(e, "rec_submission_decided"));
    }
  };
  const detach = async () => {
    if (!open) return;
    setError(null);
    try {
      await api.del(`/submissions/${open.id}/recordings/${recordingId}`);
      await load();
    } catch (e) {
      if (e instanceof ApiError) setError(recordingFailure(e, "rec_submission_decided"));
    }
  };
  const remove = async () => {
    if (!window.confirm(t("rec_delete_confirm"))) return;
    try {
      await api.del(base);
      navigate(`/vessels/${vesselId}/recordings`);
    } catch (e) {
      if (e instanceof ApiError) setError(recordingFailure(e, "rec_delete_in_review"));
    }
  };

  if (!rec) return error ? <Banner kind="error">{error}</Banner> : <p class="muted">{t("loading")}</p>;
  const r = rec.results;
  const hs = r.conditions.hs_m;
  const attached = open !== null && rec.submission_ids.includes(open.id);
  return (
    <div data-lang={lang}>
      <header class="page-head">
        <h1>
          {t("rec_title")}: {rec.filename} <span class="muted">{rec.seat_row ?? `ss ${rec.ss}`}</span>
        </h1>
        <div class="actions">
          <a class="btn" href={`/api/v1${base}/file`} download>
            {t("rec_download")}
          </a>
          <span class="muted" title={rec.sha256} data-testid="recording-sha256">
            {t("rec_sha256")} {rec.sha256.slice(0, 16)}…
          </span>
          {canEditVessels(me) && open && !attached && (
            <button class="btn" onClick={attach} data-testid="recording-attach">
              {t("rec_attach")}
            </button>
          )}
          {rec.submission_ids.length > 0 && <span class="badge" data-testid="recording-attached">{t("rec_attached")}</span>}
          {canEditVessels(me) && open && attached && (
            <button class="btn" onClick={detach} data-testid="recording-detach">
              {t("rec_detach")}
            </button>
          )}
          {canEditVessels(me) && (
            <button class="btn btn-danger" onClick={remove} data-testid="recording-delete">
              {t("rec_delete")}
            </button>
          )}
          <a class="btn" href={`/vessels/${vesselId}/recordings`} onClick={linkClick}>
            {t("back")}
          </a>
        </div>
      </header>
      {error && <Banner kind="error">{error}</Banner>}
      <section class="card">
        {r.legs.map((leg) => (
          <p key={leg.index} class="verdict" data-testid="recording-verdict">
            <strong>{verdictText(leg, hs, leg.prediction_missing)}</strong>
          </p>
        ))}
        <p class="muted">
          {t("rec_format")}:{" "}
          {[
            named("rec_format", r.recording.format),
            r.recording.accel_unit === "G" ? "G" : "m/s²",
            named("rec_axes", r.recording.axes),
            `${r.recording.sample_rate_hz} Hz`,
            t("rec_samples", { n: r.recording.samples }),
            ...(r.recording.gravity_g != null ? [t("rec_gravity", { g: r.recording.gravity_g.toFixed(3) })] : []),
          ].join(getLangSeparator())}{" "}
          · {Math.round(r.recording.duration_s)} s ·{" "}
          <span data-testid="recording-time-base">
            {t("rec_time_base")}: {named("rec_time_base", r.recording.time_base)}
          </span>
        </p>
      </section>
      <section class="card">
        <h2>{t("rec_legs")}</h2>
        <table class="list" data-testid="recording-legs">
          <thead>
            <tr>
              <th>{t("rec_leg")}</th>
              <th>{t("rec_speed")}</th>
              <th>{t("rec_encounters")}</th>
              <th>{t("rec_period")}</th>
              <th>{t("rec_significant")}</th>
              <th>{t("rec_tenth")}</th>
              <th>{t("rec_max")}</th>
              <th>{t("rec_max_1000")}</th>
              <th>{t("rec_predicted")}</th>
              <th>{t("rec_ratio")}</th>
              <th>{t("rec_beyond_1g")}</th>
              <th>{t("rec_impacts")}</th>
              <th>{t("rec_slams")}</th>
            </tr>
          </thead>
          <tbody>
            {r.legs.map((leg) => {
              const ratio = leg.prediction?.measured_over_predicted;
              const interval = leg.down.max_1000_interval_g;
              return (
                <tr key={leg.index}>
                  <td>
                    {leg.index + 1} <span class="muted">({Math.round(leg.start_s)}–{Math.round(leg.end_s)} s)</span>
                  </td>
                  <td class="num">{leg.speed_kn === null ? "–" : leg.speed_kn.toFixed(1)}</td>
                  <td class="num">{leg.encounters}</td>
                  <td class="num">{g2(leg.encounter_period_s)}</td>
                  <td class="num">{g2(leg.down.significant_g)}</td>
                  <td class="num">{g2(leg.down.tenth_g)}</td>
                  <td class="num">{g2(leg.down.max_g)}</td>
                  <td class="num">
                    {g2(leg.down.max_1000_g)} {interval && <span class="muted">({g2(interval[0])}–{g2(interval[1])})</span>}
                  </td>
                  <td class="num">{leg.prediction ? g2(leg.prediction.down.max_1000_g) : t("rec_no_prediction")}</td>
                  <td class={`num${ratio && ratio.max_1000_interval[0] > 1 ? " changed" : ""}`}>
                    {ratio ? `${g2(ratio.max_1000)} (${g2(ratio.max_1000_interval[0])}–${g2(ratio.max_1000_interval[1])})` : "–"}
                  </td>
                  <td class="num">
                    {leg.beyond_1g.count} ({g2(leg.beyond_1g.per_minute)} {t("rec_per_minute")})
                  </td>
                  <td class="num" data-testid="recording-impacts">
                    {leg.seat_impact.lift_offs} ({g2(leg.seat_impact.max_impact_velocity_mps)})
                    {leg.seat_impact.dangerous > 0 && <> · {t("rec_dangerous", { n: leg.seat_impact.dangerous })}</>}
                    {(leg.seat_impact.beyond_model_range ?? 0) > 0 && <> · {t("rec_beyond_model", { n: leg.seat_impact.beyond_model_range ?? 0 })}</>}
                  </td>
                  <td class="num" data-testid="recording-slams">
                    {leg.slams ? `${leg.slams.count} (${g2(leg.slams.per_minute)} ${t("rec_per_minute")}, ${g2(leg.slams.max_peak_g)} G)` : "–"}
                  </td>
                </tr>
              );
            })}
          </tbody>
        </table>
        {r.legs.some((leg) => leg.warnings.includes("fewer_than_200_encounters")) && <p class="muted">{t("rec_few_encounters")}</p>}
        {r.legs.some((leg) => (leg.seat_impact.beyond_model_range ?? 0) > 0) && <p class="muted">{t("rec_beyond_model_note")}</p>}
        {r.legs.some((leg) => leg.slams) && <p class="muted">{t("rec_slams_note")}</p>}
        <Repairs results={r} />
        {r.legs.some((leg) => leg.prediction?.flags.length) && (
          <p class="muted">
            {t("rec_envelope")} {[...new Set(r.legs.flatMap((leg) => leg.prediction?.flags ?? []))].map(flagText).join(lang === "ja" ? "、" : ", ")}
          </p>
        )}
      </section>
      <section class="card">
        <h2>{t("rec_series")}</h2>
        <Series results={r} />
      </section>
      <section class="card">
        <h2>{t("rec_histogram")}</h2>
        {r.legs.map((leg) => (
          <div key={leg.index}>
            <h3>
              {t("rec_leg")} {leg.index + 1}
              {leg.speed_kn !== null ? ` · ${leg.speed_kn.toFixed(1)} kn` : ""}
            </h3>
            <Histogram leg={leg} />
          </div>
        ))}
      </section>
    </div>
  );
}

/** For the review screen: the recordings attached to a submission, with their verdicts. */
export function SubmissionRecordings({ submissionId }: { submissionId: string }) {
  useLang();
  const [items, setItems] = useState<RecordingSummary[] | null>(null);
  useEffect(() => {
    api
      .get<RecordingSummary[]>(`/submissions/${submissionId}/recordings`)
      .then((r) => setItems(r.data))
      .catch(() => setItems([]));
  }, [submissionId]);
  return (
    <section class="card" data-testid="submission-recordings">
      <h2>{t("rec_in_review")}</h2>
      {items && items.length === 0 ? <p class="muted">{t("rec_in_review_none")}</p> : <RecordingList items={items ?? []} />}
    </section>
  );
}
