// Plotly graphs beside the chart: limit speed against wave height per seat row, and the downward
// 1/1000 acceleration along the hull at a chosen speed and sea. Both call the stateless estimate API.
import type Plotly from "plotly.js-basic-dist-min";
import { useEffect, useRef, useState } from "preact/hooks";
import { api, ApiError } from "../api";
import { failureText } from "../fieldErrors";
import { getLang, t, useLang, type Lang } from "../i18n";
import { PLOTLY_JA } from "../i18n_briefing";
import { plotText } from "../plotText";
import type { Acceleration, LimitSpeed, Particulars } from "../types";
import { Field, NumberInput } from "./fields";

const HS_GRID = Array.from({ length: 12 }, (_, i) => Math.round((i + 1) * 0.25 * 100) / 100);
const SS_GRID = Array.from({ length: 41 }, (_, i) => i * 0.25);
const DEBOUNCE_MS = 400;
const COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"];

interface Props {
  particulars: Particulars | null;
  rows: { label: string; ss: number }[];
  thresholdG: number | null;
}

// Plotly is most of the bundle: load it only when a graph is first drawn, not for login or lists.
let plotly: Promise<typeof Plotly> | null = null;
function loadPlotly(): Promise<typeof Plotly> {
  plotly ??= import("plotly.js-basic-dist-min").then(
    (m) => m.default,
    (e) => {
      // Offline before the chunk came: forget the failure so the next draw fetches it again.
      plotly = null;
      throw e;
    },
  );
  return plotly;
}

// The toolbar keeps what a reader of a chart uses (save as PNG, zoom, pan, reset) and nothing that sends
// the vessel's data anywhere (Plotly's "share" to its cloud is on by default in this build); its tooltips
// and notices follow the app's language (PLOTLY_JA: the bundled build has no ja locale).
const PLOT_BUTTONS_REMOVED = [
  "lasso2d",
  "select2d",
  "sendDataToCloud",
  "hoverClosestCartesian",
  "hoverCompareCartesian",
  "toggleSpikelines",
] as const;

export function plotConfig(lang: Lang): Partial<Plotly.Config> {
  return {
    displaylogo: false,
    responsive: true,
    showSendToCloud: false,
    showEditInChartStudio: false,
    showLink: false,
    modeBarButtonsToRemove: [...PLOT_BUTTONS_REMOVED] as Plotly.ModeBarDefaultButtons[],
    locale: lang,
    locales: { ja: { dictionary: PLOTLY_JA, format: {} } },
  } as Partial<Plotly.Config>;
}

export function usePlot(data: Partial<Plotly.PlotData>[] | null, layout: Partial<Plotly.Layout>, onFailure: (failed: boolean) => void) {
  const ref = useRef<HTMLDivElement>(null);
  const alive = useRef(true);
  // Draws run one after another, and none after the graph has left the page: Plotly fails on a
  // purged div (seen as "_redrawFromAutoMarginCount" of undefined when leaving the editor).
  const queue = useRef<Promise<unknown>>(Promise.resolve());
  useEffect(() => {
    const el = ref.current;
    if (!el || !data) return;
    queue.current = queue.current
      .then(loadPlotly)
      .then((P) => (alive.current ? P.react(el, data, layout, plotConfig(getLang())) : undefined))
      .then(
        () => alive.current && onFailure(false),
        () => alive.current && onFailure(true),
      );
  });
  useEffect(() => {
    const el = ref.current;
    return () => {
      alive.current = false;
      void queue.current.then(() => el && plotly?.then((P) => P.purge(el)));
    };
  }, []);
  return ref;
}

function useDebounced<T>(value: T, ms: number): T {
  const [v, set] = useState(value);
  useEffect(() => {
    const id = setTimeout(() => set(value), ms);
    return () => clearTimeout(id);
  }, [JSON.stringify(value)]);
  return v;
}

export function Graphs({ particulars, rows, thresholdG }: Props) {
  useLang();
  const [speed, setSpeed] = useState<number | null>(particulars?.service_speed_kn ?? null);
  // The speed follows the service speed until the user picks one of their own.
  const speedTouched = useRef(false);
  useEffect(() => {
    if (!speedTouched.current && particulars) setSpeed(particulars.service_speed_kn);
  }, [particulars?.service_speed_kn]);
  const [hs, setHs] = useState<number | null>(1.0);
  const [limit, setLimit] = useState<LimitSpeed | null>(null);
  const [acc, setAcc] = useState<Acceleration | null>(null);
  const [error, setError] = useState<string | null>(null);
  const [plotFailed, setPlotFailed] = useState(false);
  const input = useDebounced({ particulars, rows, speed, hs }, DEBOUNCE_MS);

  useEffect(() => {
    const p = input.particulars;
    if (!p) return;
    const ctl = new AbortController();
    const calls: Promise<void>[] = [];
    if (input.rows.length) {
      calls.push(
        api
          .post<LimitSpeed>("/estimate/limit-speed", { particulars: p, ss: input.rows.map((r) => r.ss), hs_m: HS_GRID }, { signal: ctl.signal, quiet: true })
          .then((r) => setLimit(r.data)),
      );
    }
    if (input.speed !== null && input.hs !== null && !Number.isNaN(input.speed) && !Number.isNaN(input.hs)) {
      calls.push(
        api
          .post<Acceleration>(
            "/estimate/acceleration",
            { particulars: { lpp_m: p.lpp_m, beam_m: p.beam_m, deadrise_deg: p.deadrise_deg }, ss: SS_GRID, speed_kn: input.speed, hs_m: input.hs },
            { signal: ctl.signal, quiet: true },
          )
          .then((r) => setAcc(r.data)),
      );
    }
    Promise.all(calls)
      .then(() => setError(null))
      .catch((e) => {
        // In the user's language, as every other failure (a lost network said as such, not as `network (0)`).
        if (e instanceof ApiError) setError(failureText(e));
      });
    return () => ctl.abort();
  }, [input]);

  const service = particulars?.service_speed_kn ?? null;
  const limitData: Partial<Plotly.PlotData>[] | null =
    limit && service !== null
      ? limit.ss.map((ss, i) => ({
          x: limit.hs_m,
          // null means the service speed is fine at that sea: plot it at the service speed.
          y: limit.speed_kn[i].map((v) => (v === null ? service : v)),
          name: plotText(`${rows[i]?.label ?? ""} (ss ${ss.toFixed(1)})`),
          mode: "lines+markers",
          type: "scatter",
          line: { color: COLOURS[i % COLOURS.length] },
        }))
      : null;
  const limitRef = usePlot(limitData, {
    title: { text: t("graph_limit_title"), font: { size: 14 } },
    xaxis: { title: { text: t("hs_m") }, range: [0, 3.1] },
    yaxis: { title: { text: t("speed_kn") }, rangemode: "tozero" },
    // Fixed margins: auto-expanding ones redraw later, on their own timer, even after a purge.
    margin: { l: 56, r: 16, t: 40, b: 110, autoexpand: false } as Partial<Plotly.Margin>, // autoexpand: missing from the typings
    height: 380,
    legend: { orientation: "h", y: -0.3, yanchor: "top" },
    shapes:
      particulars === null
        ? []
        : [
            { type: "line", xref: "paper", x0: 0, x1: 1, y0: particulars.min_speed_kn, y1: particulars.min_speed_kn, line: { dash: "dot", color: "#b8860b" } },
          ],
  }, setPlotFailed);

  const accData: Partial<Plotly.PlotData>[] | null = acc
    ? [
        { x: acc.ss, y: acc.down.max_1000_g, name: t("accel_g"), mode: "lines", type: "scatter", line: { color: "#1f4e79" } },
        {
          x: rows.map((r) => r.ss),
          y: rows.map((r) => interpolate(acc.ss, acc.down.max_1000_g, r.ss)),
          text: rows.map((r) => plotText(r.label)),
          name: t("seat_row"),
          mode: "text+markers",
          textposition: "top center",
          type: "scatter",
          marker: { size: 9, color: "#d9822b" },
        },
      ]
    : null;
  const accRef = usePlot(accData, {
    title: { text: t("graph_acc_title"), font: { size: 14 } },
    xaxis: { title: { text: "ss (AP 0 → FP 10)" }, range: [0, 10], dtick: 1 },
    yaxis: { title: { text: t("accel_g") }, rangemode: "tozero" },
    margin: { l: 56, r: 16, t: 40, b: 48, autoexpand: false } as Partial<Plotly.Margin>,
    height: 320,
    showlegend: false,
    shapes:
      thresholdG === null
        ? []
        : [{ type: "line", xref: "paper", x0: 0, x1: 1, y0: thresholdG, y1: thresholdG, line: { dash: "dash", color: "#c0392b" } }],
  }, setPlotFailed);

  return (
    <section class="graphs" aria-label={t("graphs")}>
      {error && <div class="field-error graphs-error">{error}</div>}
      {plotFailed && <div class="field-error graphs-error">{t("err_network")}</div>}
      <div class="graph-col">
        <div class="graph" ref={limitRef} data-testid="graph-limit" />
      </div>
      <div class="graph-col">
        <div class="graph-controls">
          <Field field="graph.speed_kn" label={t("speed_kn")}>
            <NumberInput
              field="graph.speed_kn"
              value={speed}
              onValue={(v) => {
                speedTouched.current = true;
                setSpeed(v);
              }}
            />
          </Field>
          <Field field="graph.hs_m" label={t("hs_m")}>
            <NumberInput field="graph.hs_m" value={hs} onValue={setHs} />
          </Field>
        </div>
        <div class="graph" ref={accRef} data-testid="graph-acc" />
      </div>
    </section>
  );
}

function interpolate(xs: number[], ys: number[], x: number): number {
  for (let i = 1; i < xs.length; i++) {
    if (x <= xs[i]) {
      const f = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
      return ys[i - 1] + f * (ys[i] - ys[i - 1]);
    }
  }
  return ys[ys.length - 1];
}
