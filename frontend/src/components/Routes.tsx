// A vessel's routes (name, length, typical mean period per band) and the voyage-exposure chart of one of them.
import { fieldErrorText } from "../fieldErrors";
import { useEffect, useState } from "preact/hooks";
import { api, ApiError, qs } from "../api";
import { t } from "../i18n";
import type { Chart, Page, VoyageRoute } from "../types";
import { failureText } from "../fieldErrors";
import { ChartTable } from "./ChartTable";
import { Banner, Field, localNumberError, NumberInput, TextInput, type FieldErrors } from "./fields";

interface Props {
  vesselId: string;
  canEdit: boolean;
  bands: number[];
}

export function Routes({ vesselId, canEdit, bands }: Props) {
  const [routes, setRoutes] = useState<VoyageRoute[]>([]);
  const [name, setName] = useState("");
  const [lengthKm, setLengthKm] = useState<number | null>(null);
  const [periods, setPeriods] = useState<Record<number, number | null>>({});
  const [errors, setErrors] = useState<FieldErrors>({});
  const [notice, setNotice] = useState<string | null>(null);
  const [busy, setBusy] = useState(false);
  const [selected, setSelected] = useState("");
  const [chart, setChart] = useState<Chart | null>(null);
  const [chartError, setChartError] = useState<string | null>(null);

  const load = async () => {
    try {
      setRoutes((await api.get<Page<VoyageRoute>>(`/vessels/${vesselId}/routes${qs({ limit: 100 })}`)).data.items);
    } catch (e) {
      if (e instanceof ApiError) setNotice(failureText(e));
    }
  };
  useEffect(() => void load(), [vesselId]);

  useEffect(() => {
    setChart(null);
    setChartError(null);
    if (!selected) return;
    const ctl = new AbortController();
    api
      .get<Chart>(`/vessels/${vesselId}/chart${qs({ route: selected })}`, { signal: ctl.signal })
      .then((r) => setChart(r.data))
      .catch((e) => e instanceof ApiError && setChartError(failureText(e)));
    return () => ctl.abort();
  }, [vesselId, selected]);

  const add = async () => {
    const errs: FieldErrors = {};
    if (!name.trim()) errs.name = t("required");
    const le = localNumberError(lengthKm, true);
    if (le) errs.length_km = le;
    const bandPeriods = bands.filter((b) => periods[b] !== null && periods[b] !== undefined).map((b) => ({ band_m: b, t1_s: periods[b] as number }));
    bandPeriods.forEach((p, i) => {
      if (Number.isNaN(p.t1_s)) errs[`band_periods.${i}.t1_s`] = t("not_a_number");
    });
    setErrors(errs);
    if (Object.keys(errs).length) return;
    setBusy(true);
    setNotice(null);
    try {
      await api.post<VoyageRoute>(`/vessels/${vesselId}/routes`, { name: name.trim(), length_km: lengthKm, band_periods: bandPeriods });
      setName("");
      setLengthKm(null);
      setPeriods({});
      await load();
    } catch (e) {
      if (!(e instanceof ApiError)) throw e;
      if (e.kind === "invalid") {
        const out: FieldErrors = {};
        for (const f of e.fieldErrors) out[f.field] = fieldErrorText(f);
        setErrors(out);
      } else setNotice(failureText(e));
    } finally {
      setBusy(false);
    }
  };

  const remove = async (route: VoyageRoute) => {
    if (!window.confirm(t("route_delete_confirm", { name: route.name }))) return;
    try {
      await api.del(`/vessels/${vesselId}/routes/${route.id}`);
      if (selected === route.id) setSelected("");
      await load();
    } catch (e) {
      if (e instanceof ApiError) setNotice(failureText(e));
    }
  };

  // The API reports band periods by their index in the sent (sorted) list; show each at its band's input.
  const sentBands = bands.filter((b) => periods[b] !== null && periods[b] !== undefined);
  const periodError = (b: number) => errors[`band_periods.${sentBands.indexOf(b)}.t1_s`];

  return (
    <div class="routes" data-testid="routes">
      {notice && <Banner kind="error">{notice}</Banner>}
      <table class="list" data-testid="routes-list">
        <thead>
          <tr>
            <th>{t("route_name")}</th>
            <th>{t("route_length_km")}</th>
            <th>{t("route_periods")}</th>
            {canEdit && <th>{t("actions")}</th>}
          </tr>
        </thead>
        <tbody>
          {routes.length === 0 && (
            <tr>
              <td colSpan={canEdit ? 4 : 3} class="muted">
                {t("no_routes")}
              </td>
            </tr>
          )}
          {routes.map((r) => (
            <tr key={r.id} data-testid="route-row">
              <td>{r.name}</td>
              <td>{r.length_km}</td>
              <td>{r.band_periods.length ? r.band_periods.map((p) => `${t("band_upto", { h: p.band_m.toFixed(1) })}: ${p.t1_s} s`).join(" · ") : t("route_tied_sea")}</td>
              {canEdit && (
                <td>
                  <button class="btn btn-small btn-danger" onClick={() => void remove(r)} data-testid="route-delete">
                    {t("delete_row")}
                  </button>
                </td>
              )}
            </tr>
          ))}
        </tbody>
      </table>
      {canEdit && (
        <div class="route-add">
          <h3>{t("route_add")}</h3>
          <div class="form-grid">
            <Field field="route-name" label={t("route_name")} error={errors.name}>
              <TextInput field="route-name" value={name} onValue={setName} error={errors.name} />
            </Field>
            <Field field="route-length_km" label={t("route_length_km")} error={errors.length_km}>
              <NumberInput field="route-length_km" value={lengthKm} onValue={setLengthKm} error={errors.length_km} />
            </Field>
          </div>
          <fieldset class="route-periods">
            <legend>{t("route_periods_legend")}</legend>
            <div class="form-grid">
              {bands.map((b) => (
                <Field key={b} field={`route-t1-${b}`} label={t("band_upto", { h: b.toFixed(1) })} error={periodError(b)}>
                  <NumberInput field={`route-t1-${b}`} value={periods[b] ?? null} onValue={(v) => setPeriods((p) => ({ ...p, [b]: v }))} error={periodError(b)} />
                </Field>
              ))}
            </div>
          </fieldset>
          <p class="muted">{t("route_period_help")}</p>
          <button class="btn" onClick={() => void add()} disabled={busy} data-testid="route-add">
            {t("route_add")}
          </button>
        </div>
      )}
      <div class="route-chart">
        <h3>{t("voyage_chart")}</h3>
        <label for="route-select">{t("route_select")}</label>{" "}
        <select id="route-select" value={selected} onChange={(e) => setSelected((e.currentTarget as HTMLSelectElement).value)} data-testid="route-select">
          <option value="">{t("route_none")}</option>
          {routes.map((r) => (
            <option key={r.id} value={r.id}>
              {r.name} ({r.length_km} km)
            </option>
          ))}
        </select>
        <p class="muted">{t("voyage_chart_help")}</p>
        {chartError && <Banner kind="error">{chartError}</Banner>}
        {selected && !chart && !chartError && <p class="muted">{t("loading")}</p>}
        {chart && (
          <div data-testid="route-chart">
            <ChartTable chart={chart} />
          </div>
        )}
      </div>
    </div>
  );
}
