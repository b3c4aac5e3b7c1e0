import { useEffect, useState } from "preact/hooks";
import { api, ApiError, qs } from "../api";
import { Banner } from "../components/fields";
import { StatusBadge } from "../components/StatusBadge";
import { t, useLang } from "../i18n";
import { linkClick } from "../router";
import type { Me, Page, Vessel } from "../types";
import { canEditVessels, failureText } from "./VesselEditor";

export function Fleet({ me }: { me: Me }) {
  useLang();
  const [vessels, setVessels] = useState<Vessel[] | null>(null);
  const [error, setError] = useState<ApiError | null>(null);
  const canEdit = canEditVessels(me);

  useEffect(() => {
    api
      .get<Page<Vessel>>(`/vessels${qs({ limit: 200 })}`)
      .then((r) => setVessels(r.data.items))
      .catch((e) => e instanceof ApiError && setError(e));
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
      {vessels && vessels.length === 0 && <p class="muted">{t("no_vessels")}</p>}
      {vessels && vessels.length > 0 && (
        <table class="list" data-testid="fleet">
          <thead>
            <tr>
              <th>{t("vessel_name")}</th>
              <th>{t("registration_number")}</th>
              <th>{t("revision")}</th>
              <th>{t("chart_status")}</th>
              <th>{t("approval_number")}</th>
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
                <td>{v.approval?.number ?? "–"}</td>
              </tr>
            ))}
          </tbody>
        </table>
      )}
    </div>
  );
}
