// API shapes as in docs/contract.md.
import type { Position } from "./geometry";

export type Role = "viewer" | "editor" | "org_admin" | "reviewer" | "system_admin";

export interface Me {
  id: string | null;
  email: string | null;
  role: Role;
  organisation: { id: number | string; name: string; kind: "operator" | "inspector"; time_zone?: string };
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
  approval: { number: string; approved_at: string; status: "valid" | "superseded" | "revoked"; revision: number } | null;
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
  message_ja?: string;
}

export type CellStatus = "service" | "limit" | "below_min";

export interface ChartCell {
  band_m: number;
  status: CellStatus;
  speed_kn: number | null;
  color: "green" | "orange" | "yellow";
  flags: string[];
  impact?: CellImpact | null;
  /** Waves met over the route (voyage-exposure charts only). */
  encounters?: number | null;
}

export interface Chart {
  engine_version: string;
  service_speed_kn: number;
  min_speed_kn: number;
  bands_m: number[];
  criterion: { kind: string; threshold_g: number; statistic: string; route_length_km?: number | null };
  options?: { route?: { id: string; name: string } };
  over_top_band: { above_m: number; status: string; color: string; advice: string } | null;
  rows: { label: string; ss: number; cells: ChartCell[] }[];
  flags: string[];
  warnings?: Warning[];
}

export interface Submission {
  id: string;
  vessel_id: string;
  vessel_name: string;
  organisation: { id: string; name: string };
  revision: number;
  status: "submitted" | "approved" | "rejected" | "withdrawn";
  comment: string | null;
  submitted_at: string;
  submitted_by: string;
  reviewed_at: string | null;
  reviewed_by: string | null;
  review_comment: string | null;
  chart_digest: string;
  approval: { number: string; status: "valid" | "superseded" | "revoked"; approved_at: string } | null;
}

export interface Token {
  id: string;
  name: string;
  role: "viewer" | "editor";
  prefix: string;
  created_at: string;
  last_used_at: string | null;
  revoked_at: string | null;
}

export interface User {
  id: string;
  email: string;
  role: Role;
  active: boolean;
  created_at: string;
}

export interface VerifyResult {
  approval_number: string;
  status: "valid" | "superseded" | "revoked";
  vessel_name: string;
  registration_number: string | null;
  revision: number;
  approved_at: string;
  approving_organisation: string;
  chart_digest: string;
  superseded_by: string | null;
  revoked_at: string | null;
}

// Issue 6: seat impact, routes, the morning briefing and the validation report.
export type Risk = "danger" | "caution" | "none";

export interface CellImpact {
  accel_g: number;
  lift_off: boolean;
  impact_velocity_mps: number | null;
  max_separation_m: number | null;
  risk: Risk;
  /** Envelope flags of what the impact used, and `impact_model_range` (then no velocity). */
  flags?: string[];
}

export interface VoyageRoute {
  id: string;
  vessel_id: string;
  name: string;
  length_km: number;
  band_periods: { band_m: number; t1_s: number }[];
  waypoints?: { lat: number; lon: number }[];
  timetable?: string[];
  timezone?: string;
  created_at: string;
}

/** The chart a briefing may never exceed: the approved one, else the current default chart. */
export interface BriefingChart {
  source: "approved" | "default" | "computed";
  approved: boolean;
  approval_number: string | null;
  digest: string | null;
  revision: number | null;
  band_m: number | null;
  above_top_band: boolean;
}

export interface Briefing {
  sea: { hs_m: number; t1_s: number; tied: boolean };
  crossing_speed_kn: number;
  route_length_km: number | null;
  rows: {
    label: string;
    ss: number;
    /** null when suspended */
    max_speed_kn: number | null;
    /** today's sea alone, before the chart's ceiling; null: not reached up to the service speed */
    computed_speed_kn: number | null;
    chart_cell: { band_m: number; status: CellStatus; speed_kn: number | null } | null;
    status: CellStatus | "suspend";
    close_at_crossing: boolean;
    flags: string[];
  }[];
  options: { closed_rows: string[]; speed_kn: number; passage_min: number | null; delay_min: number | null }[];
  flags: string[];
  verdict: "sail" | "close_rows" | "suspend";
  suspend_reason: "above_top_band" | "no_open_row" | null;
  bounding_chart: BriefingChart;
  bounding_charts: BriefingChart[];
  messages: Record<"ja" | "en", { verdict: string; bounding_chart: string[] }>;
  vessel: { id: string; name: string; revision: number };
  service_speed_kn: number;
  min_speed_kn: number;
  route: VoyageRoute | null;
  warnings: Warning[];
}

export interface ValidationReport {
  cases: { case: string; quantity: string; printed: number; expected: number; computed: number | null; relative_error: number | null; note: string; note_ja?: string }[];
  charts: {
    vessel: string;
    seat_row: string;
    ss: number;
    band_m: number;
    published: string;
    jci2014: string;
    exact: string;
    jci2014_kn: number | null;
    exact_kn: number | null;
    exact_edge: string;
    exact_edge_kn: number | null;
    worst_hs_m: number | null;
    band_worst_lower_by_kn: number | null;
    jci2014_matches: boolean;
    exact_within_tolerance: boolean;
  }[];
  impact: { position: string; accel_g: number; published_mps: number | null; computed_mps: number | null; published_m: number | null; computed_m: number | null }[];
  errata: { where: string; printed: string; used: string; where_ja?: string; used_ja?: string }[];
  summary: {
    chart_cells: number;
    jci2014_matches: number;
    exact_tolerance_kn: number;
    exact_within_tolerance: number;
    band_worst_differs: number;
    case_values: number;
  };
}

// --- departure planner (GET /vessels/{id}/routes/{route_id}/departures) ---
export interface RouteForecast {
  id: string;
  format: "gpv_grib2" | "open_meteo" | "csv";
  source: string;
  issued_at: string;
  age_h: number;
  max_age_h: number;
  stale: boolean;
  valid_from: string;
  valid_until: string;
  points: number;
  flags: string[];
}

export interface PlannedDeparture {
  departure_at: string;
  passage_window_min: number;
  sea: { hs_m: number; t1_s: number; tied: boolean; heading: "head" | "beam" | "following" | null; heading_deg: number | null; flags: string[] };
  verdict: "sail" | "close_rows" | "suspend" | "no_basis";
  rows: { label: string; ss: number; max_speed_kn: number | null; status: "service" | "limit" | "below_min" | "suspend"; close_at_crossing: boolean }[];
  options: { closed_rows: string[]; speed_kn: number; passage_min: number | null; delay_min: number | null }[];
  messages?: Record<string, { verdict: string }>;
  problem: { detail: string } | null;
}

export interface DeparturesPlan {
  route: VoyageRoute;
  forecast: RouteForecast;
  from: string;
  hours: number;
  service_speed_kn: number;
  min_speed_kn: number;
  departures: PlannedDeparture[];
  uncovered_departures: string[];
}
