// The app's names for the API's shapes. Every type here is the generated one (api.gen.ts, from the
// OpenAPI document by scripts/api_types.py); nothing is copied by hand, so a change of the contract is a
// compile error here rather than a wrong screen.
import type { components } from "./api.gen";

type Schemas = components["schemas"];

export type Me = Schemas["MeOut"];
export type Role = Me["role"];
export type Particulars = Schemas["ParticularsOut"];
export type SeatRowIn = Schemas["SeatRowIn"];
export type SeatRowOut = Schemas["SeatRowOut"];
export type Vessel = Schemas["VesselOut"];
export type VesselStatus = Vessel["status"];
export type Revision = Schemas["RevisionOut"];
/** An entry of GET /vessels/{id}/revisions; with ?include=inputs it carries particulars and seat rows. */
export type RevisionSummary = Schemas["RevisionSummary"];
/** A summary asked for with ?include=inputs: its particulars and seat rows are there. */
export type RevisionWithInputs = RevisionSummary & { particulars: Particulars; seat_rows: SeatRowOut[] };

/** Any page of a list endpoint (they share one shape: Page_VesselOut_, Page_SubmissionOut_, …). */
export type Page<T> = Omit<Schemas["Page_VesselOut_"], "items"> & { items: T[] };

export type Warning = Schemas["WarningOut"];

/** A chart of a vessel (GET /vessels/{id}/chart) or of an estimate (POST /estimate/chart). */
export type Chart = Schemas["ChartOut"] | Schemas["EstimateChartOut"];
export type ChartCell = Schemas["ChartCellOut"];
export type Acceleration = Schemas["AccelerationOut"];
export type LimitSpeed = Schemas["LimitSpeedOut"];
export type CellStatus = ChartCell["status"];
export type CellImpact = Schemas["CellImpactOut"];
export type Risk = CellImpact["risk"];

export type Submission = Schemas["SubmissionOut"];
export type Token = Schemas["TokenOut"];
export type User = Schemas["UserOut"];
export type VerifyResult = Schemas["VerificationOut"];
export type AuditEntry = Schemas["AuditEntryOut"];
export type Webhook = Schemas["WebhookOut"];
export type Delivery = Schemas["DeliveryOut"];

export type VoyageRoute = Schemas["RouteOut"];
export type Briefing = Schemas["BriefingOut"];
/** The chart a briefing may never exceed: the approved one, else the current default chart. */
export type BriefingChart = Schemas["BriefingChartOut"];
export type ValidationReport = Schemas["ValidationReportOut"];

export type RecordingSummary = Schemas["RecordingOut"];
export type RecordingDetail = Schemas["RecordingDetailOut"];
export type EvidenceStation = Schemas["EvidenceStationOut"];

// The departure planner (GET /vessels/{id}/routes/{route_id}/departures).
export type RouteForecast = Schemas["ForecastOut"];
export type PlannedDeparture = Schemas["DepartureOut"];
export type DeparturesPlan = Schemas["DeparturesOut"];
