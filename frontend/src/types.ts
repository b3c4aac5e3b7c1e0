// API shapes as in docs/contract.md.
import type { Position } from "./geometry";

export type Role = "operator_viewer" | "operator_editor" | "org_admin" | "jci_reviewer" | "system_admin";

export interface Me {
  id: number | string;
  email: string;
  role: Role;
  organisation: { id: number | string; name: string; kind: "operator" | "inspector" };
  csrf_token: string;
}

export interface Particulars {
  lpp_m: number;
  beam_m: number;
  deadrise_deg: number;
  service_speed_kn: number;
  min_speed_kn: number;
  lcg_ss: number | null;
}

export interface SeatRowIn {
  label: string;
  seats: number;
  position: Position;
}

export interface SeatRowOut extends SeatRowIn {
  ss: number;
}

export type VesselStatus = "draft" | "submitted" | "approved" | "rejected" | "superseded" | "revoked";

export interface Revision {
  number: number;
  particulars: Particulars;
  seat_rows: SeatRowOut[];
  locked: boolean;
  created_at: string;
}

export interface Vessel {
  id: number | string;
  name: string;
  registration_number: string | null;
  gross_tonnage: number | null;
  hull_type_note: string | null;
  archived: boolean;
  status: VesselStatus;
  current_revision: Revision | null;
  approval: { number: string; approved_at: string; status: string } | null;
}

export interface Page<T> {
  items: T[];
  total: number;
  limit: number;
  offset: number;
}

export interface Warning {
  field: string;
  code: string;
  message: string;
}

export type CellStatus = "service" | "limit" | "below_min";

export interface ChartCell {
  band_m: number;
  status: CellStatus;
  speed_kn: number | null;
  color: "green" | "orange" | "yellow";
  flags: string[];
}

export interface Chart {
  engine_version: string;
  service_speed_kn: number;
  min_speed_kn: number;
  bands_m: number[];
  criterion: { kind: string; threshold_g: number; statistic: string };
  over_top_band: { above_m: number; status: string; color: string; advice: string } | null;
  rows: { label: string; ss: number; cells: ChartCell[] }[];
  flags: string[];
  warnings?: Warning[];
}

export interface Submission {
  id: number | string;
  vessel_id: number | string;
  vessel_name: string;
  organisation_name: string;
  revision_number: number;
  status: "submitted" | "approved" | "rejected" | "withdrawn";
  submitted_at: string;
  decided_at: string | null;
  reviewer_email: string | null;
  comment: string | null;
  approval_number: string | null;
}

export interface Token {
  id: number | string;
  name: string;
  created_at: string;
  last_used_at: string | null;
  revoked: boolean;
}

export interface User {
  id: number | string;
  email: string;
  role: Role;
}

export interface VerifyResult {
  approval_number: string;
  vessel_name: string;
  revision: number;
  status: "valid" | "superseded" | "revoked";
  approved_at: string;
  chart_digest: string;
}
