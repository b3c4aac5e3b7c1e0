// Plotly sets trace names, point texts, titles and hover labels as its own HTML subset (<a href>, <b>,
// <br>, <span style>…) and decodes &amp; &lt; &gt;: user text goes through plotText first, so that a seat
// label shows as typed and can never become a link or styled markup. Every Plotly text property the app
// fills from data must be wrapped (tests/security/test_injection.py checks the sources).
export function plotText(text: string): string {
  return text.replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;");
}
