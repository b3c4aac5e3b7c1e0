// Every user-visible string, Japanese first. The chosen language persists in localStorage.
import { useEffect, useState } from "preact/hooks";
import { UX_MESSAGES } from "./i18n_ux";

export type Lang = "ja" | "en";

const TABLE = {
  app_title: { ja: "腰椎骨折事故を防ぐための操船資料", en: "Bridge chart for preventing lumbar fractures" },
  app_short: { ja: "safespeed", en: "safespeed" },
  lang_toggle: { ja: "English", en: "日本語" },
  lang_toggle_label: { ja: "表示言語を英語に切り替える", en: "Switch the display language to Japanese" },
  loading: { ja: "読み込み中…", en: "Loading…" },
  // auth
  login_title: { ja: "ログイン", en: "Log in" },
  email: { ja: "メールアドレス", en: "Email" },
  password: { ja: "パスワード", en: "Password" },
  login: { ja: "ログイン", en: "Log in" },
  logout: { ja: "ログアウト", en: "Log out" },
  login_failed: { ja: "メールアドレスまたはパスワードが違います。", en: "The email or password is wrong." },
  login_rate_limited: { ja: "ログインの試行が多すぎます。しばらく待ってからやり直してください。", en: "Too many login attempts. Wait a while and try again." },
  signed_in_as: { ja: "ログイン中", en: "Signed in as" },
  // nav
  nav_fleet: { ja: "船舶一覧", en: "Fleet" },
  nav_review: { ja: "審査待ち", en: "Review queue" },
  nav_admin: { ja: "組織の管理", en: "Organisation" },
  nav_verify: { ja: "承認番号の確認", en: "Verify an approval" },
  // failures
  err_network: { ja: "サーバーに接続できません。ネットワークを確認してください。接続が戻ると自動で再試行します。", en: "Cannot reach the server. Check the network; it retries when the connection is back." },
  err_server: { ja: "サーバーでエラーが発生しました。時間をおいて再度お試しください。", en: "The server had an error. Please try again in a moment." },
  err_forbidden: { ja: "この操作を行う権限がありません。", en: "You are not allowed to do this." },
  err_not_found: { ja: "見つかりません。", en: "Not found." },
  err_session: { ja: "セッションが切れました。もう一度ログインしてください。", en: "Your session has ended. Please log in again." },
  err_conflict: { ja: "この船舶は他の人によって更新されています。最新の内容を読み込み直してください（あなたの変更は失われます）。", en: "Someone else has changed this vessel. Reload the latest version (your changes will be lost)." },
  reload: { ja: "最新を読み込む", en: "Reload latest" },
  err_invalid: { ja: "入力内容に誤りがあります。赤字の項目を確認してください。", en: "Some entries are invalid. Check the fields marked in red." },
  unsaved_confirm: { ja: "保存していない変更があります。このページを離れますか？", en: "You have unsaved changes. Leave this page?" },
  dismiss: { ja: "閉じる", en: "Dismiss" },
  // fleet
  fleet_title: { ja: "船舶一覧", en: "Fleet" },
  new_vessel: { ja: "船舶を追加", en: "Add a vessel" },
  vessel_name: { ja: "船名", en: "Vessel name" },
  registration_number: { ja: "船舶番号", en: "Registration number" },
  gross_tonnage: { ja: "総トン数", en: "Gross tonnage" },
  hull_type_note: { ja: "船型（備考）", en: "Hull type (note)" },
  chart_status: { ja: "操船資料の状態", en: "Chart status" },
  revision: { ja: "版", en: "Revision" },
  approval_number: { ja: "承認番号", en: "Approval number" },
  no_vessels: { ja: "船舶が登録されていません。", en: "No vessels yet." },
  status_draft: { ja: "作成中", en: "Draft" },
  status_submitted: { ja: "審査中", en: "Submitted" },
  status_approved: { ja: "承認済み", en: "Approved" },
  status_rejected: { ja: "差し戻し", en: "Rejected" },
  status_superseded: { ja: "失効（新版承認）", en: "Superseded" },
  status_revoked: { ja: "取消し", en: "Revoked" },
  status_withdrawn: { ja: "取下げ", en: "Withdrawn" },
  status_valid: { ja: "有効", en: "Valid" },
  // editor
  vessel: { ja: "船舶", en: "Vessel" },
  particulars: { ja: "主要目", en: "Principal particulars" },
  lpp_m: { ja: "垂線間長 Lpp [m]", en: "Length Lpp [m]" },
  beam_m: { ja: "幅 B [m]", en: "Beam B [m]" },
  deadrise_deg: { ja: "デッドライズ角 β [度]", en: "Deadrise β [deg]" },
  service_speed_kn: { ja: "基準速度 [kn]", en: "Service speed [kn]" },
  min_speed_kn: { ja: "最低速度 [kn]", en: "Minimum speed [kn]" },
  lcg_ss: { ja: "重心位置 LCG [ss]（任意）", en: "LCG station [ss] (optional)" },
  save: { ja: "保存", en: "Save" },
  saving: { ja: "保存中…", en: "Saving…" },
  saved: { ja: "保存しました（第{n}版）。", en: "Saved (revision {n})." },
  unsaved: { ja: "未保存の変更があります", en: "Unsaved changes" },
  locked_note: { ja: "この版は申請済みのため変更できません。保存すると新しい版になります。", en: "This revision was submitted and is locked; saving makes a new revision." },
  required: { ja: "入力してください", en: "Required" },
  not_a_number: { ja: "数値を入力してください", en: "Enter a number" },
  allowed: { ja: "許容範囲", en: "allowed" },
  warning: { ja: "注意", en: "Warning" },
  // layout
  layout_title: { ja: "座席配置", en: "Seating layout" },
  layout_help: { ja: "座席列をドラッグするか、選択して矢印キー（←→、Shiftで1.0刻み）で移動できます。位置は0.1 ss または 0.1 m 単位に揃います。", en: "Drag a seat row, or select it and move it with the arrow keys (← →, Shift for 1.0 steps). Positions snap to 0.1 ss or 0.1 m." },
  add_row: { ja: "座席列を追加", en: "Add a seat row" },
  delete_row: { ja: "削除", en: "Delete" },
  row_label: { ja: "列名", en: "Label" },
  seats: { ja: "座席数", en: "Seats" },
  position: { ja: "位置", en: "Position" },
  position_ref: { ja: "基準", en: "Reference" },
  ref_ss: { ja: "ss", en: "ss" },
  ref_from_fp_m: { ja: "FPから [m]", en: "m from FP" },
  ref_from_ap_m: { ja: "APから [m]", en: "m from AP" },
  station_ss: { ja: "ss", en: "ss" },
  no_rows: { ja: "座席列がありません。「座席列を追加」で追加してください。", en: "No seat rows. Use “Add a seat row”." },
  plan_view: { ja: "平面図（縮尺どおり）", en: "Plan view (to scale)" },
  bow: { ja: "船首", en: "Bow" },
  stern: { ja: "船尾", en: "Stern" },
  row_n: { ja: "第{n}列", en: "Row {n}" },
  row_at: { ja: "{label}：{seats}席、ss {ss}", en: "{label}: {seats} seats, ss {ss}" },
  // chart
  live_chart: { ja: "操船資料（入力に合わせて更新）", en: "Chart (updates as you edit)" },
  chart_updating: { ja: "更新中…", en: "Updating…" },
  chart_needs_input: { ja: "主要目と座席列を入力すると表示されます。", en: "Enter the particulars and seat rows to see the chart." },
  wave_height: { ja: "有義波高 H1/3", en: "Wave height H1/3" },
  seat_row: { ja: "座席列", en: "Seat row" },
  cell_service: { ja: "基準速度", en: "Service" },
  cell_limit: { ja: "制限速度", en: "Limit speed" },
  cell_below_min: { ja: "{v}ノット以下", en: "{v} kn or less" },
  band_upto: { ja: "〜{h} m", en: "up to {h} m" },
  band_over: { ja: "{h} m超", en: "over {h} m" },
  legend: { ja: "凡例", en: "Legend" },
  legend_service: { ja: "緑「基準速度」：基準速度（{v}ノット）で航行してよい範囲", en: "Green “Service”: may proceed at the service speed ({v} kn)" },
  legend_limit: { ja: "橙「数値」：表示の速力（ノット）以下に減速して航行すべき範囲", en: "Orange “number”: slow down to the speed shown (kn) or less" },
  legend_below_min: { ja: "黄「{v}ノット以下」：最低速度（{v}ノット）以下で航行すべき範囲", en: "Yellow “{v} kn or less”: proceed at the minimum speed ({v} kn) or less" },
  advice_suspend: { ja: "運航中止", en: "Suspend" },
  graphs: { ja: "グラフ", en: "Graphs" },
  graph_limit_title: { ja: "座席列ごとの制限速力と波高", en: "Limit speed against wave height, per seat row" },
  graph_acc_title: { ja: "船長方向の下向き加速度（1/1000最大値）", en: "Downward acceleration along the hull (1/1000 maximum)" },
  speed_kn: { ja: "速力 [kn]", en: "Speed [kn]" },
  hs_m: { ja: "有義波高 [m]", en: "Wave height [m]" },
  accel_g: { ja: "加速度 [G]", en: "Acceleration [G]" },
  criterion_line: { ja: "基準値", en: "Criterion" },
  // actions
  download_pdf_ja: { ja: "PDF（日本語）", en: "PDF (Japanese)" },
  download_pdf_en: { ja: "PDF（英語）", en: "PDF (English)" },
  submit: { ja: "承認を申請", en: "Submit for approval" },
  submit_confirm: { ja: "第{n}版を承認申請します。申請後この版は変更できません。", en: "Submit revision {n} for approval? The revision is locked afterwards." },
  submitted_ok: { ja: "申請しました。", en: "Submitted." },
  save_first: { ja: "先に保存してください。", en: "Save first." },
  history: { ja: "改訂履歴", en: "Revision history" },
  changes: { ja: "変更点", en: "What changed" },
  first_revision: { ja: "初版", en: "First revision" },
  no_changes: { ja: "変更なし", en: "No changes" },
  created_at: { ja: "作成日時", en: "Created" },
  row_added: { ja: "座席列「{label}」を追加", en: "Added row “{label}”" },
  row_removed: { ja: "座席列「{label}」を削除", en: "Removed row “{label}”" },
  row_moved: { ja: "座席列「{label}」 ss {from} → {to}", en: "Row “{label}” ss {from} → {to}" },
  row_seats: { ja: "座席列「{label}」 座席数 {from} → {to}", en: "Row “{label}” seats {from} → {to}" },
  // review
  review_title: { ja: "審査待ちの申請", en: "Submission queue" },
  filter_status: { ja: "状態", en: "Status" },
  filter_search: { ja: "船名・会社名で絞り込み", en: "Filter by vessel or company" },
  all: { ja: "すべて", en: "All" },
  organisation: { ja: "会社", en: "Company" },
  submitted_at: { ja: "申請日時", en: "Submitted" },
  no_submissions: { ja: "該当する申請はありません。", en: "No submissions match." },
  open: { ja: "開く", en: "Open" },
  submission: { ja: "申請", en: "Submission" },
  diff_title: { ja: "前回承認版との違い", en: "Difference from the last approved revision" },
  no_previous_approval: { ja: "承認済みの版はありません（初回申請）。", en: "No earlier approved revision (first submission)." },
  comment: { ja: "コメント", en: "Comment" },
  approve: { ja: "承認する", en: "Approve" },
  reject: { ja: "差し戻す", en: "Reject" },
  revoke_approval: { ja: "承認を取り消す", en: "Revoke the approval" },
  revoke_reason: { ja: "取消しの理由", en: "Reason for revoking" },
  revoke_needs_reason: { ja: "取消しには理由が必要です。", en: "A revocation needs a reason." },
  revoke_approval_confirm: { ja: "承認番号 {number} を取り消します。この操作は元に戻せません。", en: "Revoke approval {number}? This cannot be undone." },
  reject_needs_comment: { ja: "差し戻しにはコメントが必要です。", en: "A rejection needs a comment." },
  decided: { ja: "処理しました：{status}", en: "Done: {status}" },
  this_revision: { ja: "今回の申請", en: "This submission" },
  approved_revision: { ja: "前回承認版", en: "Last approved" },
  field: { ja: "項目", en: "Field" },
  before: { ja: "前", en: "Before" },
  after: { ja: "後", en: "After" },
  // admin
  admin_title: { ja: "組織の管理", en: "Organisation admin" },
  users: { ja: "ユーザー", en: "Users" },
  role: { ja: "役割", en: "Role" },
  add_user: { ja: "ユーザーを追加", en: "Add user" },
  role_viewer: { ja: "閲覧者", en: "Viewer" },
  role_editor: { ja: "編集者", en: "Editor" },
  role_org_admin: { ja: "組織管理者", en: "Organisation admin" },
  role_reviewer: { ja: "JCI審査者", en: "JCI reviewer" },
  role_system_admin: { ja: "システム管理者", en: "System admin" },
  user_active: { ja: "有効", en: "Active" },
  user_inactive: { ja: "無効", en: "Deactivated" },
  deactivate: { ja: "無効にする", en: "Deactivate" },
  deactivate_confirm: { ja: "このユーザーを無効にしますか？ログインできなくなります。", en: "Deactivate this user? They will no longer be able to log in." },
  user_added: { ja: "ユーザーを追加しました。", en: "User added." },
  tokens: { ja: "APIトークン", en: "API tokens" },
  token_name: { ja: "トークン名", en: "Token name" },
  create_token: { ja: "トークンを発行", en: "Create token" },
  token_once: { ja: "このトークンは今回しか表示されません。安全な場所に保存してください：", en: "This token is shown only once. Store it somewhere safe:" },
  last_used: { ja: "最終使用", en: "Last used" },
  never: { ja: "未使用", en: "Never" },
  revoke: { ja: "無効にする", en: "Revoke" },
  token_role: { ja: "権限", en: "Access" },
  approving_organisation: { ja: "承認機関", en: "Approved by" },
  superseded_by: { ja: "後継の承認番号", en: "Superseded by" },
  revoked_at: { ja: "取消日", en: "Revoked on" },
  revoke_confirm: { ja: "このトークンを無効にしますか？", en: "Revoke this token?" },
  no_tokens: { ja: "トークンはありません。", en: "No tokens." },
  // webhooks: events out (components/Webhooks.tsx)
  wh_title: { ja: "ウェブフック（イベント通知）", en: "Webhooks (event notifications)" },
  wh_help: { ja: "申請・承認・資料の再発行などが起きると、指定したURLへ署名付きで通知します。届かなかった通知は間隔をあけて再送します。", en: "When a submission, approval or chart changes, a signed notification is sent to the URL. Failed notifications are retried with growing intervals." },
  wh_url: { ja: "通知先URL", en: "Endpoint URL" },
  wh_event_types: { ja: "通知するイベント", en: "Events" },
  wh_add: { ja: "通知先を追加", en: "Add endpoint" },
  wh_none: { ja: "通知先はありません。", en: "No endpoints." },
  wh_secret_once: { ja: "署名用の秘密鍵は今回しか表示されません。受信側に設定してください：", en: "The signing secret is shown only once. Configure it at the receiver:" },
  wh_enabled: { ja: "有効", en: "Enabled" },
  wh_disabled: { ja: "停止中", en: "Stopped" },
  wh_stopped: { ja: "通知先 {url} は配信に{n}回続けて失敗したため、{at}に停止しました。受信側を直してから「再開」を押してください。", en: "Endpoint {url} was stopped on {at} after {n} failed deliveries in a row. Fix the receiver, then press Resume." },
  wh_enable: { ja: "再開", en: "Resume" },
  wh_delete: { ja: "削除", en: "Delete" },
  wh_delete_confirm: { ja: "この通知先を削除しますか？未配信の通知は送られなくなります。", en: "Delete this endpoint? Notifications not yet delivered will not be sent." },
  wh_log: { ja: "配信履歴", en: "Delivery log" },
  wh_log_empty: { ja: "配信履歴はありません。", en: "No deliveries yet." },
  wh_event: { ja: "イベント", en: "Event" },
  wh_event_at: { ja: "発生日時", en: "Occurred" },
  wh_attempts: { ja: "試行回数", en: "Attempts" },
  wh_last_result: { ja: "直近の結果", en: "Last result" },
  wh_last_attempt: { ja: "直近の試行", en: "Last attempt" },
  wh_next_attempt: { ja: "（次回 {at}）", en: "(next {at})" },
  wh_send_again: { ja: "再送", en: "Send again" },
  wh_http_status: { ja: "応答コード {code}", en: "HTTP status {code}" },
  wh_no_answer: { ja: "応答なし（接続できませんでした）", en: "No answer (could not connect)" },
  wh_status_pending: { ja: "配信待ち", en: "Pending" },
  wh_status_delivered: { ja: "配信済み", en: "Delivered" },
  wh_status_failed: { ja: "配信失敗", en: "Failed" },
  wh_status_cancelled: { ja: "取消し", en: "Cancelled" },
  wh_type_submission_submitted: { ja: "審査申請", en: "Submission submitted" },
  wh_type_submission_approved: { ja: "承認", en: "Submission approved" },
  wh_type_submission_rejected: { ja: "差し戻し", en: "Submission rejected" },
  wh_type_submission_withdrawn: { ja: "申請の取下げ", en: "Submission withdrawn" },
  wh_type_approval_revoked: { ja: "承認の取消し", en: "Approval revoked" },
  wh_type_approval_superseded: { ja: "承認の失効（新版承認）", en: "Approval superseded" },
  wh_type_chart_reissued: { ja: "資料の再発行（計算エンジン更新）", en: "Chart re-issued (new engine version)" },
  wh_type_recording_added: { ja: "計測記録の追加", en: "Recording added" },
  // end webhooks
  // verify
  verify_title: { ja: "承認番号の確認", en: "Verify an approval" },
  verify_help: { ja: "操船資料に記載の承認番号を入力してください。", en: "Enter the approval number printed on the chart." },
  verify: { ja: "確認", en: "Verify" },
  verify_unknown: { ja: "この承認番号は登録されていません。", en: "This approval number is not on record." },
  verify_valid: { ja: "有効な承認です", en: "This approval is valid" },
  verify_superseded: { ja: "この承認は新しい版の承認により失効しています", en: "This approval has been superseded by a later one" },
  verify_revoked: { ja: "この承認は取り消されています", en: "This approval has been revoked" },
  approved_at: { ja: "承認日", en: "Approved on" },
  chart_digest: { ja: "資料のダイジェスト", en: "Chart digest" },
  back: { ja: "戻る", en: "Back" },
  actions: { ja: "操作", en: "Actions" },
  // seat-impact risk, routes and voyage exposure, the morning briefing, the validation page (issue 6)
  yes: { ja: "あり", en: "yes" },
  no: { ja: "なし", en: "no" },
  print: { ja: "印刷", en: "Print" },
  risk_toggle: { ja: "座席での衝撃リスクで色分けする", en: "Shade by seat-impact risk" },
  risk_note: {
    ja: "推定値です：規則波モデルにより、その座席列の乗客がその波高帯を基準速度のまま航行した場合の浮き上がりと着座時の衝撃速度を求めています（数値はセルにカーソルを合わせるか、セルを選択すると表示されます）。",
    en: "An estimate: a regular-wave model of a passenger in that seat row staying at the service speed in that wave band — lift-off and the speed of hitting the seat again (hover over or focus a cell for the numbers).",
  },
  risk_legend: { ja: "衝撃リスクの凡例", en: "Seat-impact risk legend" },
  risk_danger: { ja: "危険", en: "Danger" },
  risk_caution: { ja: "注意", en: "Caution" },
  risk_none: { ja: "浮き上がりなし", en: "No lift-off" },
  risk_legend_danger: { ja: "浮き上がり、着座衝撃速度 2.0 m/s 超（またはモデルの適用範囲外）", en: "lift-off, seat impact faster than 2.0 m/s (or beyond the model's range)" },
  risk_legend_caution: { ja: "浮き上がり、着座衝撃速度 2.0 m/s 以下", en: "lift-off, seat impact at 2.0 m/s or less" },
  risk_legend_none: { ja: "座席から浮き上がらない", en: "the passenger stays in the seat" },
  impact_lift_off: { ja: "浮き上がり：{v}", en: "Lift-off: {v}" },
  impact_velocity: { ja: "着座衝撃速度：{v} m/s", en: "Seat-impact velocity: {v} m/s" },
  impact_separation: { ja: "最大離間：{v} m", en: "Largest separation: {v} m" },
  impact_accel: { ja: "使用した下向き加速度：{v} G（基準速度）", en: "Downward acceleration used: {v} G (at the service speed)" },
  // Envelope and model-range flags by code (the engine's LIMITS texts), for chart cells and impacts.
  flag_lpp_m: { ja: "Lppが13〜25 mの範囲外", en: "Lpp outside 13–25 m" },
  flag_lpp_over_b: { ja: "Lpp/Bが3〜6の範囲外", en: "Lpp/B outside 3–6" },
  flag_deadrise_deg: { ja: "デッドライズ角が10〜30°の範囲外", en: "deadrise outside 10–30°" },
  flag_speed_kn: { ja: "速力が45ノット超", en: "speed above 45 kn" },
  flag_hs_m: { ja: "有義波高が3.0 m超", en: "wave height above 3.0 m" },
  flag_t1_s: { ja: "平均波周期が7.22秒超", en: "mean wave period above 7.22 s" },
  flag_wavelength_m: { ja: "波長が81 m超", en: "wavelength above 81 m" },
  flag_froude_extrapolated: { ja: "フルード数が1.36超：水槽試験データ範囲外の外挿", en: "Froude number above 1.36: coefficients extrapolated beyond the tank data" },
  flag_limit_hs_above_3m: { ja: "限界波高が3.0 m超", en: "limit wave height above 3.0 m" },
  flag_steep_sea: { ja: "波形勾配が水槽試験データより急（T1が3.86·√H1/3未満）", en: "sea steeper than the tank data (T1 below 3.86·√H1/3)" },
  flag_impact_model_range: { ja: "着座衝撃が浮き上がりモデルの適用範囲外：危険として扱い、衝突速度は示さない", en: "seat impact beyond the lift-off model's range: treated as dangerous, no impact velocity given" },
  encounters_n: { ja: "N={n}", en: "N={n}" },
  voyage_criterion: {
    ja: "基準：航路「{name}」（{km} km）で出会う波の数 N に対する下向き加速度の期待最大値が {g} G を超えないこと（各セルの N は出会う波の数）。",
    en: "Criterion: the expected maximum downward acceleration over the N waves met on route “{name}” ({km} km) stays within {g} G (N in each cell: waves met).",
  },
  routes_title: { ja: "航路", en: "Routes" },
  route_name: { ja: "航路名", en: "Route name" },
  route_length_km: { ja: "航路長 [km]", en: "Length [km]" },
  route_periods: { ja: "波高帯ごとの平均波周期", en: "Mean wave period per band" },
  route_periods_legend: { ja: "波高帯ごとの平均波周期 T1 [s]（任意）", en: "Mean wave period T1 per band [s] (optional)" },
  route_period_help: { ja: "周期を入力しない波高帯は、波高に応じた標準的な周期（風浪の関係）で計算します。", en: "Bands without a period use the period tied to the wave height (wind sea)." },
  route_tied_sea: { ja: "すべて標準周期（風浪の関係）", en: "all tied to the wave height (wind sea)" },
  route_add: { ja: "航路を追加", en: "Add a route" },
  route_delete_confirm: { ja: "航路「{name}」を削除しますか？", en: "Delete route “{name}”?" },
  no_routes: { ja: "航路が登録されていません。", en: "No routes yet." },
  voyage_chart: { ja: "航路での操船資料（参考）", en: "Chart for a route (reference)" },
  route_select: { ja: "基準とする航路", en: "Route" },
  route_none: { ja: "選択してください", en: "Choose a route" },
  voyage_chart_help: {
    ja: "保存済みの最新版で計算します。航路で出会う波の数による参考資料で、承認される操船資料（1/1000最大値）とは別のものです。",
    en: "Computed on the latest saved revision. A reference based on the waves met on the route; the chart for approval (1/1000 maximum) is separate.",
  },
  briefing_open_link: { ja: "出航前ブリーフィング", en: "Morning briefing" },
  briefing_title: { ja: "出航前ブリーフィング", en: "Morning briefing" },
  briefing_hs: { ja: "予報の有義波高 H1/3 [m]", en: "Forecast wave height H1/3 [m]" },
  briefing_t1: { ja: "予報の平均波周期 T1 [s]（任意）", en: "Forecast mean period T1 [s] (optional)" },
  briefing_speed: { ja: "航海速力 [kn]", en: "Crossing speed [kn]" },
  briefing_route: { ja: "航路（任意）", en: "Route (optional)" },
  briefing_no_route: { ja: "指定しない", en: "None" },
  briefing_help: {
    ja: "周期を空欄にすると、波高に応じた標準的な周期（風浪の関係）を使います。速力の初期値は基準速度です。",
    en: "Leave the period empty to use the period tied to the wave height (wind sea). The speed starts at the service speed.",
  },
  briefing_run: { ja: "計算する", en: "Calculate" },
  briefing_computed_at: { ja: "計算日時：{at}", en: "Computed: {at}" },
  briefing_sea: { ja: "海象：H1/3 {hs} m、T1 {t1} s", en: "Sea: H1/3 {hs} m, T1 {t1} s" },
  briefing_tied: { ja: "（周期は波高から求めた標準値）", en: "(period tied to the wave height)" },
  briefing_crossing: { ja: "航海速力 {v} ノット", en: "Crossing speed {v} kn" },
  briefing_on_route: { ja: "航路「{name}」{km} km", en: "route “{name}”, {km} km" },
  briefing_close_rows: { ja: "{v} ノットで航行する場合、座席列 {rows} を使用禁止にしてください。", en: "At {v} kn, close seat rows {rows}." },
  briefing_all_open: { ja: "{v} ノットではすべての座席列を使用できます。", en: "At {v} kn every seat row may be used." },
  briefing_rows_title: { ja: "座席列ごとの上限速力（−1 G を超えない最高速力）", en: "Highest speed per seat row (staying within −1 G)" },
  briefing_max_speed: { ja: "上限速力", en: "Highest speed" },
  briefing_at_crossing: { ja: "{v} ノットで", en: "At {v} kn" },
  briefing_up_to_service: { ja: "基準速度（{v} kn）まで可", en: "Up to the service speed ({v} kn)" },
  briefing_close: { ja: "使用禁止", en: "Close" },
  briefing_open: { ja: "使用可", en: "Open" },
  briefing_options_title: { ja: "選択肢：閉鎖する座席列と速力、所要時間", en: "Options: rows closed, speed and passage time" },
  briefing_options_no_route: { ja: "航路を指定すると所要時間と遅れ（分）が表示されます。", en: "Choose a route to see the passage time and delay in minutes." },
  briefing_closed_rows: { ja: "使用禁止にする座席列", en: "Rows closed" },
  briefing_none_closed: { ja: "なし（全列使用）", en: "None (all rows open)" },
  briefing_passage_min: { ja: "所要時間 [分]", en: "Passage [min]" },
  briefing_delay_min: { ja: "遅れ [分]", en: "Delay [min]" },
  briefing_suspend: { ja: "運航中止", en: "Suspend" },
  briefing_chart_cell: { ja: "操船資料の値", en: "Chart cell" },
  briefing_today: { ja: "本日の海象だけの計算値", en: "Today's sea alone" },
  briefing_over_top_band: { ja: "最上段超", en: "above top band" },
  briefing_no_options_suspend: { ja: "運航中止のため、減速・閉鎖の選択肢はありません。", en: "The voyage is suspended: there is no speed or row option." },
  briefing_model_note: {
    ja: "向かい波の中を一定の速力で直進し、避航などの操船をしない場合（最も厳しい条件）の計算です。",
    en: "Computed for constant speed straight into head seas with no avoiding action (the severest case).",
  },
  nav_validation: { ja: "計算の検証", en: "Validation" },
  val_title: { ja: "計算エンジンの検証：公表値との比較", en: "Engine validation: the published numbers against this engine" },
  val_intro: {
    ja: "JCI 2014年報告書の計算例、6隻の例示船の操船資料、運輸安全委員会（JTSB）の座席衝撃の表に載っているすべての数値を、この計算エンジンがその場で計算した値と比べています。誤植と判断した箇所は下の正誤表に理由とともに示します。",
    en: "Every number printed in the JCI 2014 report's worked cases, the six example vessels' charts and the JTSB seat-impact table, against what this engine computes now. Where the print is judged wrong, the errata below say why.",
  },
  val_summary: { ja: "概要", en: "Summary" },
  val_sum_jci2014: { ja: "セル：JCI-2014 モードで公表の操船資料と一致", en: "cells identical to the published charts in JCI-2014 mode" },
  val_sum_exact: { ja: "セル：厳密計算モード（帯の上端の値）で公表値との差 {t} ノット以内", en: "cells within {t} kn of the published charts in exact mode at the band's upper edge" },
  val_sum_band_worst: { ja: "セル：厳密計算モードの操船資料では帯の中の最悪値が上端の値より低い（下の表）", en: "cells where exact mode's chart takes a band's worst case, lower than its edge value (table below)" },
  val_mode_exact_edge: { ja: "厳密・上端", en: "Exact, edge" },
  val_band_worst: { ja: "帯の中の最悪値（厳密計算モード）", en: "Worst case within the band (exact mode)" },
  val_band_worst_help: {
    ja: "公表の手順は各帯の上端の波高で制限速力を求めますが、帯の中でさらに低くなることがあります。厳密計算モードの操船資料は帯全体で最も低い値を示します。その値が上端の値と異なるすべての公表セルと差を示します。JCI-2014 モードは公表の手順のままです。",
    en: "The published procedure takes the limit speed at each band's upper wave height, but inside the band it can be lower. Exact mode's chart shows the lowest over the whole band; every published cell where that differs from the edge value is listed with the difference. JCI-2014 mode keeps the published procedure.",
  },
  val_vessel: { ja: "船", en: "Vessel" },
  val_band: { ja: "波高帯", en: "Band" },
  val_at_hs: { ja: "最悪となる波高", en: "At H1/3" },
  val_lower_by: { ja: "上端の値との差", en: "Lower by" },
  val_sum_cases: { ja: "個の計算例の途中値・結果を再現（最大相対誤差 {e}）", en: "worked-case values reproduced (largest relative error {e})" },
  val_modes: {
    ja: "JCI-2014 モードは報告書のプログラムと同じく、5ノット刻みで計算して直線補間し、多項式を適用範囲外でもそのまま使います。厳密計算モード（この装置の標準）は制限速力を数値的に厳密に求めます。",
    en: "JCI-2014 mode works as the report's program did: evaluated every 5 kn and interpolated linearly, the polynomials used as printed. Exact mode (this tool's default) solves for the limit speed to machine precision.",
  },
  val_cases: { ja: "計算例（§4.2.4.8.3）", en: "Worked cases (§4.2.4.8.3)" },
  val_cases_help: {
    ja: "Lpp 18.1 m、Lpp/B 4.11、β 24°、ss 8、下向き加速度。「期待値」は誤植を訂正した値で、訂正した行を色付きで示します。",
    en: "Lpp 18.1 m, Lpp/B 4.11, β 24°, ss 8, downward. “Expected” is the printed value with misprints corrected; corrected rows are shaded.",
  },
  val_case_n: { ja: "計算例 {n}", en: "Case {n}" },
  val_quantity: { ja: "量", en: "Quantity" },
  val_printed: { ja: "報告書の値", en: "Printed" },
  val_expected: { ja: "期待値", en: "Expected" },
  val_computed: { ja: "計算値", en: "Computed" },
  val_rel_error: { ja: "相対誤差", en: "Relative error" },
  val_note: { ja: "備考", en: "Note" },
  val_not_computed: { ja: "（入力値または適用外）", en: "(input or not applicable)" },
  val_charts: { ja: "例示船6隻の操船資料（144セル）", en: "The six example vessels' charts (144 cells)" },
  val_charts_help: {
    ja: "各セル：1行目が公表値、2行目が JCI-2014 モード、3行目が厳密計算モード。一致しないセルを赤で示します。",
    en: "Each cell: the published value, then JCI-2014 mode, then exact mode. The cell that differs is marked red.",
  },
  val_mode_jci2014: { ja: "JCI-2014", en: "JCI-2014" },
  val_mode_exact: { ja: "厳密", en: "Exact" },
  val_impact: { ja: "座席衝撃の表（JTSB）", en: "Seat-impact table (JTSB)" },
  val_impact_help: { ja: "下向き加速度ごとの着座衝撃速度と最大離間を、公表値と計算値で比べます。", en: "Seat-impact velocity and largest separation per downward acceleration, published against computed." },
  val_position: { ja: "位置", en: "Position" },
  val_pub_mps: { ja: "衝撃速度 公表 [m/s]", en: "Impact published [m/s]" },
  val_comp_mps: { ja: "衝撃速度 計算 [m/s]", en: "Impact computed [m/s]" },
  val_pub_m: { ja: "離間 公表 [m]", en: "Separation published [m]" },
  val_comp_m: { ja: "離間 計算 [m]", en: "Separation computed [m]" },
  val_errata: { ja: "正誤表", en: "Errata" },
  val_errata_help: {
    ja: "報告書の記載と、この計算エンジンが採用した内容です。",
    en: "What the report prints and what this engine uses instead.",
  },
  val_limit_wave: {
    ja: "報告書 §5.5 の限界波高の表がこのエンジンの値と異なる理由：それらの表は、基準船型ごとに解いた根（限界値）を各基準船自身の Lpp で換算するプログラムで作られており、§5.4 の式や報告書自身の制限速力の表と矛盾し、デッドライズ角の効果も逆になっています。このエンジンは限界波高も §3 の順計算（加速度の推定）から求めるため、その表とは一致しません。操船資料（制限速力）と公表値の比較は上の144セルのとおりです。",
    en: "Why the report's printed limit-wave-height tables (§5.5) differ from this engine: they were made by a program that converted the reference hulls' roots (the solved limit values) with each reference hull's own Lpp, so they contradict §5.4 and the report's own limit-speed tables and reverse the effect of deadrise. This engine computes limit wave heights with the forward method of §3, so it does not reproduce those tables. How the charts (limit speeds) compare with the published ones is shown cell by cell above.",
  },
  val_where: { ja: "箇所", en: "Where" },
  val_as_printed: { ja: "報告書の記載", en: "As printed" },
  val_as_used: { ja: "採用した内容と理由", en: "Used, and why" },
  ...UX_MESSAGES,
} as const satisfies Record<string, Record<Lang, string>>;

export type MsgKey = keyof typeof TABLE;

/** The whole table, for the completeness test. */
export const MESSAGES: Readonly<Record<MsgKey, Record<Lang, string>>> = TABLE;

const STORAGE_KEY = "safespeed.lang";

function initialLang(): Lang {
  try {
    const stored = localStorage.getItem(STORAGE_KEY);
    if (stored === "ja" || stored === "en") return stored;
  } catch {
    // storage blocked (private mode): fall back to the default
  }
  return "ja";
}

let current: Lang = typeof localStorage === "undefined" ? "ja" : initialLang();
const listeners = new Set<(l: Lang) => void>();

export function getLang(): Lang {
  return current;
}

export function setLang(lang: Lang): void {
  current = lang;
  try {
    localStorage.setItem(STORAGE_KEY, lang);
  } catch {
    // not persisted, still switched for this page
  }
  document.documentElement.lang = lang;
  listeners.forEach((f) => f(lang));
}

export function t(key: MsgKey, vars?: Record<string, string | number>): string {
  let s: string = TABLE[key][current];
  if (vars) for (const [k, v] of Object.entries(vars)) s = s.split(`{${k}}`).join(String(v));
  return s;
}

export function isMsgKey(key: string): key is MsgKey {
  return key in TABLE;
}

/** Re-renders the calling component when the language changes. */
export function useLang(): Lang {
  const [lang, set] = useState(current);
  useEffect(() => {
    listeners.add(set);
    return () => void listeners.delete(set);
  }, []);
  return lang;
}

