// Messages of the briefing's one answer, the review's outcome where it was clicked, the
// resubmission, Plotly's toolbar and accessibility, kept apart from i18n.ts so parallel work does not
// collide. Japanese first, every key in both languages.
export const BRIEFING_REVIEW_MESSAGES = {
  briefing_alternatives: { ja: "ほかの選択肢", en: "Other options" },
  briefing_recommended: { ja: "◎ 推奨", en: "◎ Recommended" },
  briefing_at_recommended: { ja: "推奨案（{v} ノット以下）で", en: "At the recommended {v} kn or less" },
  approved_outcome: { ja: "第{n}版を承認しました。承認番号：{number}", en: "Revision {n} approved. Approval number: {number}" },
  rejected_outcome: { ja: "第{n}版を差し戻しました。申請者にコメントが届きます。", en: "Revision {n} sent back. The submitter sees your comment." },
  revoked_outcome: { ja: "承認 {number} を取り消しました。", en: "Approval {number} revoked." },
  last_rejection: { ja: "前回の差し戻し（第{n}版、{who}、{when}）：", en: "Last rejection (revision {n}, {who}, {when}):" },
  submitter_comment: { ja: "申請者のコメント（{who}）：", en: "Submitter's comment ({who}):" },
  diff_against_previous: { ja: "承認済みの版はありません。前回申請した第{n}版（{status}）からの変更を示します。", en: "No approved revision yet: the changes since revision {n}, submitted before ({status})." },
  submit_title: { ja: "第{n}版を承認申請", en: "Submit revision {n} for approval" },
  submit_comment: { ja: "審査者へのコメント（任意）", en: "Comment for the reviewer (optional)" },
  submit_comment_help: { ja: "差し戻し後の再申請では、直した点を書いてください。", en: "After a rejection, say what you changed." },
  submit_send: { ja: "申請する", en: "Submit" },
  diff_title_previous: { ja: "前回申請版との違い", en: "Changes since the previous submission" },
  revision_n: { ja: "第{n}版", en: "Revision {n}" },
  cancel: { ja: "キャンセル", en: "Cancel" },
  skip_to_main: { ja: "本文へ移動", en: "Skip to the main content" },
  dep_grid_label: { ja: "出航便ごと・座席列ごとの判断表（横にスクロールできます）", en: "Departures by seat row (scrolls sideways)" },
} as const;

// Plotly's own toolbar and notices in Japanese (the bundled build carries no ja locale): every string of
// the buttons the app keeps, and the notices they show.
export const PLOTLY_JA = {
  "Download plot as a PNG": "グラフを PNG 画像で保存",
  "Download plot": "グラフを画像で保存",
  Zoom: "拡大（範囲を選択）",
  Pan: "移動",
  "Zoom in": "拡大",
  "Zoom out": "縮小",
  Autoscale: "全体を表示",
  "Reset axes": "軸を元に戻す",
  Reset: "元に戻す",
  "Reset view": "表示を元に戻す",
  "Reset views": "表示を元に戻す",
  "Double-click to zoom back out": "ダブルクリックで元の表示に戻ります",
  "Double-click on legend to isolate one trace": "凡例をダブルクリックすると、その線だけを表示します",
  "Taking snapshot - this may take a few seconds": "画像を作成しています（数秒かかることがあります）",
  "Preparing image - this may take a few seconds": "画像を作成しています（数秒かかることがあります）",
  "Image download succeeded": "画像を保存しました",
  "Sorry, there was a problem downloading your image!": "画像を保存できませんでした",
  "Click to enter Colorscale title": "色の凡例の題名を入力",
  "Click to enter X axis title": "横軸の題名を入力",
  "Click to enter Y axis title": "縦軸の題名を入力",
  "Click to enter Plot title": "グラフの題名を入力",
  trace: "系列",
} as const;
