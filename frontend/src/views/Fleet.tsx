import { useEffect, useState } from "preact/hooks";
import { api, ApiError, qs } from "../api";
import { Banner } from "../components/fields";
import { StatusBadge } from "../components/StatusBadge";
import { t, useLang } from "../i18n";
import { linkClick } from "../router";
import type { Me, Page, Submission, Vessel } from "../types";
import { canEditVessels } from "./VesselEditor";
import { failureText } from "../fieldErrors";

export function Fleet({ me }: { me: Me }) {
  useLang();
  const [vessels, setVessels] = useState<Vessel[] | null>(null);
  const [error, setError] = useState<ApiError | null>(null);
  // The latest rejection per vessel, so its comment shows in the list (one request for the fleet).
  const [rejections, setRejections] = useState<Map<string, Submission>>(new Map());
  const canEdit = canEditVessels(me);

  useEffect(() => {
    api
      .get<Page<Vessel>>(`/vessels${qs({ limit: 200 })}`)
      .then((r) => setVessels(r.data.items))
      .catch((e) => e instanceof ApiError && setError(e));
    api
      .get<Page<Submission>>(`/submissions${qs({ status: "rejected", limit: 200 })}`, { quiet: true })
      .then((r) => {
        const latest = new Map<string, Submission>();
        for (const s of r.data.items) if (!latest.has(String(s.vessel_id))) latest.set(String(s.vessel_id), s);
        setRejections(latest);
      })
      .catch(() => undefined);
  }, []);

  return (
    <div>
      <header class="page-head">
        <h1>{t("fleet_title")}</h1>
        {canEdit && (
          <a class="btn btn-primary" href="/vessels/new" onClick={linkClick} data-testid="new-vessel">
            {t("new_vessel")}
          </a>
        )}
      </header>
      {error && <Banner kind="error">{failureText(error)}</Banner>}
      {vessels === null && !error && <p class="muted">{t("loading")}</p>}
      {vessels && vessels.length === 0 && <p class="muted" data-testid="no-vessels">{canEdit ? t("no_vessels_do") : t("no_vessels")}</p>}
      {vessels && vessels.length > 0 && (
        <div class="table-scroll">
        <table class="list" data-testid="fleet">
          <thead>
            <tr>
              <th>{t("vessel_name")}</th>
              <th>{t("registration_number")}</th>
              <th>{t("revision")}</th>
              <th>{t("chart_status")}</th>
              <th>{t("approval_number")}</th>
              <th>{t("latest_comment")}</th>
            </tr>
          </thead>
          <tbody>
            {vessels.map((v) => (
              <tr key={v.id} data-vessel={v.name}>
                <td>
                  <a href={`/vessels/${v.id}`} onClick={linkClick}>
                    {v.name}
                  </a>
                </td>
                <td>{v.registration_number ?? "–"}</td>
                <td class="num">{v.current_revision?.number ?? "–"}</td>
                <td>
                  <StatusBadge status={v.status} />
                </td>
                <td>{v.approval ? `${v.approval.number} ${t("approval_of_revision", { n: v.approval.revision })}` : "–"}</td>
                <td class="comment-cell" data-testid="fleet-comment">
                  {v.status === "rejected" ? (rejections.get(String(v.id))?.review_comment ?? "–") : "–"}
                </td>
              </tr>
            ))}
          </tbody>
        </table>
        </div>
      )}
    </div>
  );
}
