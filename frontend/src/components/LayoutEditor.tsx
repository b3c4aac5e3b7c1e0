// Seating-layout editor: a to-scale plan view (SVG) with the ss grid, FP/AP, and seat rows as bars to
// drag or move with the arrow keys, plus a table to type each row's label, seats and position.
import type { ComponentChildren } from "preact";
import { useEffect, useRef, useState } from "preact/hooks";
import { t, type MsgKey } from "../i18n";
import {
  formatPosition,
  nudge,
  planScale,
  screenXFromSs,
  snap,
  ssFromPosition,
  ssFromScreenX,
  type Position,
  type PositionRef,
} from "../geometry";
import { FieldMessages, NumberInput, type FieldErrors } from "./fields";

export interface EditRow {
  key: number;
  label: string;
  seats: number | null;
  position: { ref: PositionRef; value: number | null };
}

// Seat pitch. A new row goes one pitch aft of the last (0.80 m: a common fore-and-aft pitch of
// passenger seats on small high-speed craft); rows closer than 0.70 m get a warning, since below that
// a seated adult's knees no longer fit between the rows, so the layout is very likely mistyped.
export const NEW_ROW_PITCH_M = 0.8;
export const MIN_PITCH_M = 0.7;
// Edits within this time form one undo step (a drag, a burst of typing).
const UNDO_COALESCE_MS = 600;
const UNDO_DEPTH = 200;

export type LayoutWarning = { kind: "order"; label: string } | { kind: "close"; a: string; b: string; gap_m: number };

/** Rows out of order (the table should run one way along the hull) and rows closer than MIN_PITCH_M. */
export function layoutWarnings(rows: EditRow[], lppM: number | null): LayoutWarning[] {
  if (lppM === null || !(lppM > 0)) return [];
  const placed = rows.map((r) => ({ label: r.label, ss: rowSs(r, lppM) })).filter((r): r is { label: string; ss: number } => r.ss !== null);
  const out: LayoutWarning[] = [];
  if (placed.length >= 3 || placed.length === 2) {
    // The first step sets the direction (bow to stern or stern to bow); a row that turns back is out of order.
    let dir = 0;
    for (let i = 1; i < placed.length; i++) {
      const d = Math.sign(placed[i].ss - placed[i - 1].ss);
      if (d === 0) continue;
      if (dir === 0) dir = d;
      else if (d !== dir) out.push({ kind: "order", label: placed[i].label });
    }
  }
  const sorted = [...placed].sort((a, b) => a.ss - b.ss);
  for (let i = 1; i < sorted.length; i++) {
    const gap = ((sorted[i].ss - sorted[i - 1].ss) * lppM) / 10;
    if (gap < MIN_PITCH_M) out.push({ kind: "close", a: sorted[i - 1].label, b: sorted[i].label, gap_m: gap });
  }
  return out;
}

/** Rows from spreadsheet cells: label, seats, position (tab- or comma-separated lines; a header line is skipped). */
export function parseRows(text: string, ref: PositionRef): { rows: { label: string; seats: number; position: { ref: PositionRef; value: number } }[]; bad: number[] } {
  const rows: { label: string; seats: number; position: { ref: PositionRef; value: number } }[] = [];
  const bad: number[] = [];
  text.split(/\r?\n/).forEach((line, i) => {
    if (!line.trim()) return;
    const cells = line.split(line.includes("\t") ? "\t" : ",").map((c) => c.trim());
    const num = (c: string | undefined) => (c === undefined ? NaN : Number(c.replace(/[０-９．]/g, (ch) => (ch === "．" ? "." : String.fromCharCode(ch.charCodeAt(0) - 0xfee0))).replace(",", ".")));
    const seats = num(cells[1]);
    const value = num(cells[2]);
    if (cells.length < 3 || !Number.isFinite(seats) || !Number.isFinite(value)) {
      if (!(i === 0 && rows.length === 0)) bad.push(i + 1); // the first line may be a header
      return;
    }
    rows.push({ label: cells[0], seats: Math.round(seats), position: { ref, value } });
  });
  return { rows, bad };
}

const VIEW_W = 1000;
const TOUCH_PX = 28; // WCAG 2.5.8 asks 24 px; a little more for a gloved finger on a wet deck
const MARGIN_X = 60;
const MARGIN_Y = 62;

// Plan shape is schematic (the particulars give no waterline): parallel sides aft of ss 6, an
// elliptic entrance forward; only Lpp and B are to scale.
export function halfBeamFraction(ss: number): number {
  if (ss <= 6) return 1;
  const u = Math.min(1, (ss - 6) / 4);
  return Math.sqrt(Math.max(0, 1 - u * u));
}

function rowSs(row: EditRow, lppM: number): number | null {
  const v = row.position.value;
  if (v === null || Number.isNaN(v)) return null;
  return ssFromPosition({ ref: row.position.ref, value: v }, lppM);
}

interface Props {
  lppM: number | null;
  beamM: number | null;
  rows: EditRow[];
  /** Gets an updater, applied to the latest rows: two events before a re-render must not lose the first. */
  onChange?: (update: (rows: EditRow[]) => EditRow[]) => void;
  selected: number | null;
  onSelect?: (key: number | null) => void;
  errors?: FieldErrors;
  readOnly?: boolean;
  /** Stations to draw faintly (e.g. the last approved layout in the review diff). */
  ghostSs?: number[];
  /** Shown beside the rows table (the live chart), so it stays in view while editing. */
  aside?: ComponentChildren;
}

/** Focuses what `find` returns once it is on the page (tried for a few frames). */
function focusWhenShown(find: () => HTMLElement | null, tries = 20): void {
  requestAnimationFrame(() => {
    const el = find();
    if (el) el.focus();
    else if (tries > 1) focusWhenShown(find, tries - 1);
  });
}

export function LayoutEditor({ lppM, beamM, rows, onChange: applyChange, selected, onSelect, errors = {}, readOnly = false, ghostSs, aside }: Props) {
  const svgRef = useRef<SVGSVGElement>(null);
  const rootRef = useRef<HTMLDivElement>(null);
  const [dragKey, setDragKey] = useState<number | null>(null);
  // Undo / redo of every change to the rows (Ctrl+Z, Ctrl+Shift+Z or Ctrl+Y).
  const undo = useRef<EditRow[][]>([]);
  const redo = useRef<EditRow[][]>([]);
  const lastEdit = useRef(0);
  const [, setHistoryTick] = useState(0);
  const [notice, setNotice] = useState<string | null>(null);
  const [pasteOpen, setPasteOpen] = useState(false);
  const [pasteText, setPasteText] = useState("");
  const [pasteRef, setPasteRef] = useState<PositionRef>("ss");
  const [pasteError, setPasteError] = useState<string | null>(null);
  const [allSeats, setAllSeats] = useState<number | null>(null);
  // Drawing units per screen pixel, so every seat row keeps a touch target of at least 24 px.
  const [unitsPerPx, setUnitsPerPx] = useState(1);
  useEffect(() => {
    const svg = svgRef.current;
    if (!svg || typeof ResizeObserver === "undefined") return;
    const ro = new ResizeObserver(() => svg.clientWidth && setUnitsPerPx(VIEW_W / svg.clientWidth));
    ro.observe(svg);
    return () => ro.disconnect();
  }, []);

  const onChange = applyChange && ((updater: (rows: EditRow[]) => EditRow[], coalesce = true) => {
    const now = Date.now();
    if (!coalesce || now - lastEdit.current > UNDO_COALESCE_MS) {
      undo.current = [...undo.current.slice(-UNDO_DEPTH + 1), rows];
      redo.current = [];
      setHistoryTick((n) => n + 1);
    }
    lastEdit.current = coalesce ? now : 0;
    applyChange(updater);
  });

  const step = (from: { current: EditRow[][] }, to: { current: EditRow[][] }) => {
    const target = from.current[from.current.length - 1];
    if (!target || !applyChange) return;
    from.current = from.current.slice(0, -1);
    to.current = [...to.current, rows];
    lastEdit.current = 0;
    applyChange(() => target);
    setHistoryTick((n) => n + 1);
    setNotice(null);
  };
  const doUndo = () => step(undo, redo);
  const doRedo = () => step(redo, undo);

  const onRootKey = (e: KeyboardEvent) => {
    if (readOnly || !(e.ctrlKey || e.metaKey)) return;
    const k = e.key.toLowerCase();
    if (k === "z" || k === "y") {
      e.preventDefault();
      if (k === "y" || e.shiftKey) doRedo();
      else doUndo();
    }
  };

  const valid = lppM !== null && beamM !== null && lppM > 0 && beamM > 0 && Number.isFinite(lppM) && Number.isFinite(beamM);
  const viewH = valid ? Math.round(Math.min(420, Math.max(200, 2 * MARGIN_Y + ((VIEW_W - 2 * MARGIN_X) * beamM) / lppM))) : 200;
  const scale = valid ? planScale(lppM, beamM, VIEW_W, viewH, MARGIN_Y) : null;
  // Centre horizontally: planScale fits by the tighter axis, so a beamy hull leaves room at the sides.
  const s = scale && { ...scale, x0: (VIEW_W - scale.lppM * scale.pxPerM) / 2 };

  // Labels of rows closer than a label's width take turns one line higher, so both stay legible.
  const raised = new Set<number>();
  if (s) {
    const placed = rows
      .map((r) => ({ key: r.key, ss: lppM ? rowSs(r, lppM) : null }))
      .filter((r): r is { key: number; ss: number } => r.ss !== null)
      .sort((a, b) => a.ss - b.ss);
    for (let i = 1; i < placed.length; i++) {
      const gapPx = screenXFromSs(placed[i].ss, s) - screenXFromSs(placed[i - 1].ss, s);
      if (gapPx < 56 && !raised.has(placed[i - 1].key)) raised.add(placed[i].key);
    }
  }

  const update = (key: number, patch: (row: EditRow) => Partial<EditRow>) =>
    onChange?.((latest) => latest.map((r) => (r.key === key ? { ...r, ...patch(r) } : r)));

  const svgX = (clientX: number, clientY: number): number => {
    const svg = svgRef.current!;
    const pt = svg.createSVGPoint();
    pt.x = clientX;
    pt.y = clientY;
    return pt.matrixTransform(svg.getScreenCTM()!.inverse()).x;
  };

  const moveTo = (row: EditRow, ss: number) => {
    if (!valid) return;
    const pos = snap(ss, row.position.ref, lppM);
    if (pos.value !== row.position.value) update(row.key, () => ({ position: pos }));
  };

  const onKey = (e: KeyboardEvent, row: EditRow) => {
    if (readOnly || !valid) return;
    const v = row.position.value;
    const steps = e.shiftKey ? 10 : 1;
    if (e.key === "ArrowRight" || e.key === "ArrowUp" || e.key === "ArrowLeft" || e.key === "ArrowDown") {
      e.preventDefault();
      const dir = e.key === "ArrowRight" || e.key === "ArrowUp" ? 1 : -1;
      const from: Position = { ref: row.position.ref, value: v === null || Number.isNaN(v) ? 0 : v };
      update(row.key, () => ({ position: nudge(from, dir * steps, lppM) }));
    } else if (e.key === "Delete" || e.key === "Backspace") {
      e.preventDefault();
      removeRow(row.key, true);
    }
  };

  const addRow = () => {
    const used = new Set(rows.map((r) => r.label));
    let n = rows.length + 1;
    while (used.has(t("row_n", { n }))) n++;
    const key = Math.max(0, ...rows.map((r) => r.key)) + 1;
    // A new row goes one seat pitch aft of the last row (in that row's reference), or amidships first.
    const last = rows[rows.length - 1];
    let position: EditRow["position"] = { ref: "ss", value: 5 };
    if (last && valid && last.position.value !== null && !Number.isNaN(last.position.value)) {
      const lastSs = rowSs(last, lppM)!;
      const ss = Math.max(0, lastSs - (10 * NEW_ROW_PITCH_M) / lppM);
      position = snap(ss, last.position.ref, lppM);
    }
    const row: EditRow = { key, label: t("row_n", { n }), seats: last?.seats ?? 10, position };
    onChange?.((latest) => [...latest, row]);
    onSelect?.(key);
  };

  const removeRow = (key: number, fromKeyboard = false) => {
    const i = rows.findIndex((r) => r.key === key);
    const label = rows[i]?.label ?? "";
    onChange?.((latest) => latest.filter((r) => r.key !== key), false);
    // Focus goes to the neighbouring row (or the add button), not back to the top of the page.
    const next = rows[i + 1] ?? rows[i - 1];
    onSelect?.(next ? next.key : null);
    setNotice(t("row_deleted_undo", { label }));
    if (fromKeyboard)
      requestAnimationFrame(() => {
        const el = next ? rootRef.current?.querySelector<SVGGElement>(`g.seat-row[data-row-key="${next.key}"]`) : rootRef.current?.querySelector<HTMLElement>("[data-testid=add-row]");
        el?.focus();
      });
  };

  const applyPaste = () => {
    const parsed = parseRows(pasteText, pasteRef);
    if (parsed.bad.length || !parsed.rows.length) {
      setPasteError(t("paste_bad", { lines: parsed.bad.join(", ") || "–" }));
      return;
    }
    const start = Math.max(0, ...rows.map((r) => r.key)) + 1;
    onChange?.((latest) => [...latest, ...parsed.rows.map((r, i) => ({ key: start + i, ...r }))], false);
    setPasteText("");
    setPasteError(null);
    setPasteOpen(false);
    setNotice(t("pasted_n", { n: parsed.rows.length }));
    // The paste box is gone with the button that had focus: go on at the first new row's label, not
    // <body> (it appears once the parent has rendered the new rows).
    focusWhenShown(() => rootRef.current?.querySelector<HTMLInputElement>(`tr[data-row-key="${start}"] input[name$=".label"]`) ?? null);
  };

  const warnings = readOnly ? [] : layoutWarnings(rows, lppM);

  const changeRef = (row: EditRow, ref: PositionRef) =>
    update(row.key, (latest) => {
      const ss = lppM !== null && lppM > 0 ? rowSs(latest, lppM) : null;
      // Keep the row where it is: re-express the same station in the new reference, snapped to its step.
      return { position: { ref, value: ss === null ? null : snap(ss, ref, lppM!).value } };
    });

  return (
    <div class="layout-editor" ref={rootRef} onKeyDown={onRootKey}>
      {!readOnly && <p class="help">{t("layout_help")}</p>}
      {!readOnly && (
        <div class="layout-toolbar" role="toolbar" aria-label={t("layout_tools")}>
          <button type="button" class="btn btn-small" onClick={doUndo} disabled={!undo.current.length} data-testid="undo" title="Ctrl+Z">
            {t("undo")}
          </button>
          <button type="button" class="btn btn-small" onClick={doRedo} disabled={!redo.current.length} data-testid="redo" title="Ctrl+Shift+Z">
            {t("redo")}
          </button>
          <button type="button" class="btn btn-small" onClick={() => setPasteOpen((o) => !o)} aria-expanded={pasteOpen} data-testid="paste-open">
            {t("paste_rows")}
          </button>
          <span class="same-seats">
            <label for="f-all-seats">{t("same_seats")}</label>{" "}
            <NumberInput field="all-seats" value={allSeats} onValue={setAllSeats} />{" "}
            <button
              type="button"
              class="btn btn-small"
              data-testid="apply-seats"
              disabled={allSeats === null || Number.isNaN(allSeats) || !rows.length}
              onClick={() => onChange?.((latest) => latest.map((r) => ({ ...r, seats: allSeats })), false)}
            >
              {t("apply_all_rows")}
            </button>
          </span>
        </div>
      )}
      {pasteOpen && !readOnly && (
        <div class="paste-box">
          <label for="f-paste">{t("paste_help")}</label>
          <textarea id="f-paste" rows={5} value={pasteText} onInput={(e) => setPasteText((e.currentTarget as HTMLTextAreaElement).value)} data-testid="paste-text" />
          <label>
            {t("position_ref")}{" "}
            <select value={pasteRef} onChange={(e) => setPasteRef((e.currentTarget as HTMLSelectElement).value as PositionRef)} data-testid="paste-ref">
              <option value="ss">{t("ref_ss")}</option>
              <option value="from_fp_m">{t("ref_from_fp_m")}</option>
              <option value="from_ap_m">{t("ref_from_ap_m")}</option>
            </select>
          </label>{" "}
          <button type="button" class="btn btn-small btn-primary" onClick={applyPaste} data-testid="paste-apply">
            {t("paste_add")}
          </button>
          {pasteError && (
            <div class="field-error" role="alert">
              {pasteError}
            </div>
          )}
        </div>
      )}
      {notice && (
        <div class="banner banner-info layout-notice" role="status" data-testid="layout-notice">
          {notice}{" "}
          {undo.current.length > 0 && (
            <button type="button" class="btn btn-small" onClick={doUndo}>
              {t("undo")}
            </button>
          )}
        </div>
      )}
      {warnings.length > 0 && (
        <ul class="layout-warnings" data-testid="layout-warnings">
          {warnings.map((w, i) => (
            <li key={i} class="field-warning" data-kind={w.kind}>
              <span class="tag tag-warning">{t("warning")}</span>{" "}
              {w.kind === "order" ? t("warn_order", { label: w.label }) : t("warn_close", { a: w.a, b: w.b, gap: w.gap_m.toFixed(2), min: MIN_PITCH_M.toFixed(2) })}
            </li>
          ))}
        </ul>
      )}
      <svg
        ref={svgRef}
        class="plan"
        viewBox={`0 0 ${VIEW_W} ${viewH}`}
        role="group"
        aria-label={t("plan_view")}
        data-testid="plan"
        onPointerMove={(e) => {
          if (dragKey === null || !s) return;
          const row = rows.find((r) => r.key === dragKey);
          if (row) moveTo(row, ssFromScreenX(svgX(e.clientX, e.clientY), s));
        }}
        onPointerUp={() => setDragKey(null)}
        onPointerCancel={() => setDragKey(null)}
      >
        {s && valid ? (
          <>
            <Hull s={s} />
            {ghostSs?.map((g, i) => {
              const x = screenXFromSs(g, s);
              return <line key={`g${i}`} class="ghost-row" x1={x} x2={x} y1={s.y0} y2={s.y0 + s.beamPx} />;
            })}
            {rows.map((row) => {
              const ss = rowSs(row, lppM);
              if (ss === null || ss < 0 || ss > 10) return null;
              const x = screenXFromSs(ss, s);
              const half = (halfBeamFraction(ss) * s.beamPx) / 2 - 4;
              const mid = s.y0 + s.beamPx / 2;
              const barW = Math.max(10, Math.min(22, 0.45 * s.pxPerM));
              const isSel = row.key === selected;
              const hasError = Object.keys(errors).some((f) => f.startsWith(`seat_rows.${rows.indexOf(row)}.`));
              return (
                <g
                  key={row.key}
                  class={`seat-row${isSel ? " selected" : ""}${hasError ? " invalid" : ""}${readOnly ? "" : " draggable"}`}
                  tabIndex={readOnly ? undefined : 0}
                  role={readOnly ? "img" : "slider"}
                  aria-label={t("row_at", { label: row.label, seats: row.seats ?? "–", ss: ss.toFixed(1) })}
                  aria-valuemin={readOnly ? undefined : 0}
                  aria-valuemax={readOnly ? undefined : 10}
                  aria-valuenow={readOnly ? undefined : ss}
                  data-row-key={row.key}
                  data-ss={ss.toFixed(2)}
                  onFocus={() => onSelect?.(row.key)}
                  onKeyDown={(e) => onKey(e, row)}
                  onPointerDown={(e) => {
                    if (readOnly) return;
                    e.preventDefault();
                    (e.currentTarget as SVGGElement).focus();
                    onSelect?.(row.key);
                    setDragKey(row.key);
                    svgRef.current?.setPointerCapture(e.pointerId);
                  }}
                >
                  {!readOnly && (
                    <rect class="seat-hit" x={x - Math.max(barW, TOUCH_PX * unitsPerPx) / 2} y={mid - Math.max(half, (TOUCH_PX * unitsPerPx) / 2)} width={Math.max(barW, TOUCH_PX * unitsPerPx)} height={Math.max(2 * half, TOUCH_PX * unitsPerPx)} />
                  )}
                  <rect class="seat-bar" x={x - barW / 2} y={mid - half} width={barW} height={2 * half} rx={3} />
                  <text class="seat-label" x={x} y={mid - half - (raised.has(row.key) ? 24 : 8)} text-anchor="middle">
                    {row.label}
                  </text>
                  <text class="seat-count" x={x} y={mid + half + 16} text-anchor="middle">
                    {row.seats ?? "–"}
                  </text>
                </g>
              );
            })}
          </>
        ) : (
          <text x={VIEW_W / 2} y={viewH / 2} text-anchor="middle" class="plan-empty">
            {t("chart_needs_input")}
          </text>
        )}
      </svg>

      <div class="layout-lower">
      <div class="rows-pane">
      <table class="rows-table">
        <thead>
          <tr>
            <th>{t("row_label")}</th>
            <th>{t("seats")}</th>
            <th>{t("position_ref")}</th>
            <th>{t("position")}</th>
            <th>{t("station_ss")}</th>
            {!readOnly && <th>{t("actions")}</th>}
          </tr>
        </thead>
        <tbody>
          {rows.length === 0 && (
            <tr>
              <td colSpan={6} class="muted">
                {t("no_rows")}
              </td>
            </tr>
          )}
          {rows.map((row, i) => {
            // The station needs Lpp only; the drawing needs B as well.
            const ss = lppM !== null && lppM > 0 ? rowSs(row, lppM) : null;
            const base = `seat_rows.${i}`;
            const posError = errors[`${base}.position.value`] ?? errors[`${base}.position`] ?? errors[`${base}.ss`];
            return (
              <tr key={row.key} class={row.key === selected ? "selected" : ""} data-row-index={i} data-row-key={row.key} onClick={() => onSelect?.(row.key)}>
                <td class="col-label" data-label={t("row_label")}>
                  {readOnly ? (
                    row.label
                  ) : (
                    <input
                      name={`${base}.label`}
                      aria-label={t("row_label")}
                      value={row.label}
                      aria-invalid={errors[`${base}.label`] ? "true" : undefined}
                      onInput={(e) => {
                        const label = (e.currentTarget as HTMLInputElement).value;
                        update(row.key, () => ({ label }));
                      }}
                    />
                  )}
                  <FieldMessages field={`${base}.label`} error={errors[`${base}.label`]} />
                </td>
                <td class="col-seats" data-label={t("seats")}>
                  {readOnly ? (
                    row.seats
                  ) : (
                    <NumberInput field={`${base}.seats`} label={t("seats")} value={row.seats} onValue={(v) => update(row.key, () => ({ seats: v }))} error={errors[`${base}.seats`]} />
                  )}
                  <FieldMessages field={`${base}.seats`} error={errors[`${base}.seats`]} />
                </td>
                <td class="col-ref" data-label={t("position_ref")}>
                  {readOnly ? (
                    t(`ref_${row.position.ref}` as MsgKey)
                  ) : (
                    <select
                      name={`${base}.position.ref`}
                      aria-label={t("position_ref")}
                      value={row.position.ref}
                      onChange={(e) => changeRef(row, (e.currentTarget as HTMLSelectElement).value as PositionRef)}
                    >
                      <option value="ss">{t("ref_ss")}</option>
                      <option value="from_fp_m">{t("ref_from_fp_m")}</option>
                      <option value="from_ap_m">{t("ref_from_ap_m")}</option>
                    </select>
                  )}
                </td>
                <td class="col-position" data-label={t("position")}>
                  {readOnly ? (
                    row.position.value === null ? "–" : formatPosition(row.position as Position)
                  ) : (
                    <NumberInput
                      field={`${base}.position.value`}
                      label={t("position")}
                      value={row.position.value}
                      onValue={(v) => update(row.key, (latest) => ({ position: { ref: latest.position.ref, value: v } }))}
                      error={posError}
                    />
                  )}
                  <FieldMessages field={`${base}.position.value`} error={posError} />
                </td>
                <td class="num col-ss" data-label={t("station_ss")} data-testid="row-ss">
                  {ss === null ? "–" : ss.toFixed(2)}
                </td>
                {!readOnly && (
                  <td class="col-actions">
                    <button type="button" class="btn-small btn-danger" onClick={() => removeRow(row.key)} data-testid="delete-row">
                      {t("delete_row")}
                    </button>
                  </td>
                )}
              </tr>
            );
          })}
        </tbody>
      </table>
      {!readOnly && (
        <button type="button" class="btn" onClick={addRow} data-testid="add-row">
          {t("add_row")}
        </button>
      )}
      <FieldMessages field="seat_rows" error={errors["seat_rows"]} />
      </div>
      {aside && <div class="aside-pane">{aside}</div>}
      </div>
    </div>
  );
}

function Hull({ s }: { s: ReturnType<typeof planScale> }) {
  const top: string[] = [];
  const bottom: string[] = [];
  const mid = s.y0 + s.beamPx / 2;
  for (let i = 0; i <= 100; i++) {
    const ss = i / 10;
    const x = screenXFromSs(ss, s);
    const h = (halfBeamFraction(ss) * s.beamPx) / 2;
    top.push(`${x.toFixed(1)},${(mid - h).toFixed(1)}`);
    bottom.unshift(`${x.toFixed(1)},${(mid + h).toFixed(1)}`);
  }
  const xAp = screenXFromSs(0, s);
  const xFp = screenXFromSs(10, s);
  // Room between the grid numbers and the hull for two lines of row labels.
  const gridTop = s.y0 - 40;
  const gridBottom = s.y0 + s.beamPx + 6;
  // Scale bar: the largest of 1/2/5/10/20 m that fits in a fifth of the hull.
  const barM = [20, 10, 5, 2, 1].find((m) => m <= s.lppM / 5) ?? 1;
  return (
    <g class="hull">
      {Array.from({ length: 11 }, (_, i) => {
        const x = screenXFromSs(i, s);
        return (
          <g key={i} class="ss-grid">
            <line x1={x} x2={x} y1={gridTop + 6} y2={gridBottom} />
            <text x={x} y={gridTop} text-anchor="middle">
              {i}
            </text>
          </g>
        );
      })}
      <polygon class="hull-outline" points={[...top, ...bottom].join(" ")} />
      <line class="centreline" x1={xAp} x2={xFp} y1={mid} y2={mid} />
      <text class="perp" x={xAp} y={gridBottom + 18} text-anchor="middle">
        AP
      </text>
      <text class="perp" x={xFp} y={gridBottom + 18} text-anchor="middle">
        FP
      </text>
      <text class="perp-note" x={xFp + 8} y={mid + 4}>
        {t("bow")} ▶
      </text>
      <text class="perp-note" x={xAp - 8} y={mid + 4} text-anchor="end">
        {t("stern")}
      </text>
      <g class="scale-bar">
        <line x1={xAp} x2={xAp + barM * s.pxPerM} y1={gridBottom + 30} y2={gridBottom + 30} />
        <text x={xAp + barM * s.pxPerM + 6} y={gridBottom + 34}>
          {barM} m
        </text>
      </g>
      <text class="ss-caption" x={xFp} y={gridBottom + 34} text-anchor="end">
        ss 0–10 · Lpp {s.lppM} m · B {Number((s.beamPx / s.pxPerM).toFixed(2))} m
      </text>
    </g>
  );
}
