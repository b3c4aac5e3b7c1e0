import { render } from "preact";
import { useEffect, useRef, useState } from "preact/hooks";
import { api, clearServerError, forgetOfflineCopies, onConnection, setCsrfToken, setUnauthorizedHandler, type ConnectionState } from "./api";
import { getLang, setLang, t, useLang } from "./i18n";
import { confirmLeave, linkClick, match, navigate, setDirty, usePath } from "./router";
import { formatDate, setTimeZone, timeZone } from "./time";
import { setYellowRule } from "./yellowRule";
import { Account, AuditLog } from "./views/Account";
import type { Me } from "./types";
import { Admin } from "./views/Admin";
import { Briefing } from "./views/Briefing";
import { Departures } from "./views/Departures";
import { Fleet } from "./views/Fleet";
import { Login } from "./views/Login";
import { RecordingView, VesselRecordings } from "./views/Recordings";
import { ReviewQueue, SubmissionView } from "./views/Review";
import { Validation } from "./views/Validation";
import { Verify } from "./views/Verify";
import { VesselEditor } from "./views/VesselEditor";
import "./styles.css";

function homeFor(me: Me): string {
  return me.role === "reviewer" ? "/review" : "/";
}

function ConnectionBanner() {
  const [state, setState] = useState<ConnectionState>({ lost: false, serverError: false });
  useEffect(() => onConnection(setState), []);
  useEffect(() => {
    // While the connection is lost, probe the server so the banner clears on its own.
    if (!state.lost) return;
    const id = setInterval(() => void fetch("/healthz").then(() => api.get("/me", { quiet: true }).catch(() => undefined), () => undefined), 5000);
    return () => clearInterval(id);
  }, [state.lost]);
  if (state.lost && state.keptAt)
    return (
      <div class="banner banner-warning sticky" role="status" data-testid="offline-copy">
        {t("offline_copy", { time: formatDate(state.keptAt) })}
      </div>
    );
  if (state.lost)
    return (
      <div class="banner banner-error sticky" role="alert" data-testid="connection-lost">
        {t("err_network")}
      </div>
    );
  if (state.serverError)
    return (
      <div class="banner banner-error sticky" role="alert" data-testid="server-error">
        {t("err_server")}{" "}
        <button class="btn btn-small" onClick={clearServerError}>
          {t("dismiss")}
        </button>
      </div>
    );
  return null;
}

// Times are shown in the organisation's zone; say which once, under the bar.
function TimeZoneNote() {
  return (
    <p class="tz-note muted small" data-testid="tz-note">
      {t("tz_note", { tz: timeZone() })}
    </p>
  );
}

function App() {
  const lang = useLang();
  const path = usePath();
  const [me, setMe] = useState<Me | null | undefined>(undefined);

  useEffect(() => {
    document.documentElement.lang = lang;
  }, [lang]);

  useEffect(() => {
    setUnauthorizedHandler(() => {
      setDirty(false);
      setMe(null);
      setCsrfToken(null);
    });
    // /auth/session answers 200 when logged out too: no 401 in the console of a public page.
    api
      .get<{ user: Me | null }>("/auth/session")
      .then((r) => {
        setCsrfToken(r.data.user?.csrf_token ?? null);
        setTimeZone(r.data.user?.organisation.time_zone);
        setYellowRule(r.data.user?.organisation.yellow_rule);
        setMe(r.data.user);
      })
      // The server unreachable (the banner says so): show the login form.
      .catch(() => setMe(null));
  }, []);

  useEffect(() => {
    if (me && path === "/login") navigate(homeFor(me), true);
  }, [me, path]);

  // After in-app navigation, focus the new page's heading (not the top of the document), so keyboard
  // and screen-reader users start where the content does.
  const firstPath = useRef(path);
  useEffect(() => {
    if (path === firstPath.current) return;
    firstPath.current = "";
    const timer = setTimeout(() => {
      const h1 = document.querySelector<HTMLElement>("main h1");
      const active = document.activeElement;
      // Never take focus from a field the user has already gone to.
      if (active instanceof HTMLInputElement || active instanceof HTMLTextAreaElement || active instanceof HTMLSelectElement) return;
      if (h1 && !h1.contains(active)) {
        h1.tabIndex = -1;
        h1.focus({ preventScroll: true });
      }
    }, 300);
    return () => clearTimeout(timer);
  }, [path]);

  const logout = async () => {
    if (!confirmLeave()) return;
    try {
      await api.post("/auth/logout");
    } finally {
      forgetOfflineCopies();
      setCsrfToken(null);
      setMe(null);
      navigate("/login");
    }
  };

  const verify = match("/verify/:number", path);
  const isVerify = path === "/verify" || verify !== null;

  let page;
  if (isVerify) page = <Verify number={verify?.number ?? null} />;
  else if (path === "/validation") page = <Validation />;
  else if (me === undefined) page = <p class="muted">{t("loading")}</p>;
  else if (me === null)
    page = (
      <Login
        onLogin={(m) => {
          setTimeZone(m.organisation.time_zone);
          setYellowRule(m.organisation.yellow_rule);
          setMe(m);
          // After a lapsed session, carry on where the user was; from /login, go home.
          if (location.pathname === "/login" || location.pathname === "/") navigate(homeFor(m), true);
        }}
      />
    );
  else {
    const vessel = match("/vessels/:id", path);
    const briefing = match("/vessels/:id/briefing", path);
    const departures = match("/vessels/:id/departures", path);
    const sub = match("/review/:id", path);
    const recordings = match("/vessels/:id/recordings", path);
    const recording = match("/vessels/:id/recordings/:rid", path);
    if (path === "/login") page = null;
    else if (briefing) page = <Briefing key={briefing.id} id={briefing.id} />;
    else if (departures) page = <Departures key={departures.id} id={departures.id} />;
    else if (recordings) page = <VesselRecordings key={recordings.id} vesselId={recordings.id} me={me} />;
    else if (recording) page = <RecordingView key={recording.rid} vesselId={recording.id} recordingId={recording.rid} me={me} />;
    else if (vessel) page = <VesselEditor key={vessel.id} id={vessel.id === "new" ? null : vessel.id} me={me} />;
    else if (sub) page = <SubmissionView id={sub.id} me={me} />;
    else if (path === "/review") page = <ReviewQueue />;
    else if (path === "/admin") page = <Admin me={me} />;
    else if (path === "/account") page = <Account me={me} />;
    else if (path === "/audit") page = <AuditLog me={me} />;
    else if (me.role === "reviewer" && path === "/") page = <ReviewQueue />;
    else page = <Fleet me={me} />;
  }

  const isReviewer = me?.role === "reviewer";
  const isAdmin = me?.role === "org_admin" || me?.role === "system_admin";
  return (
    <>
      {/* The first Tab: past the navigation to the page itself (WCAG 2.4.1). */}
      <a class="skip-link" href="#main" data-testid="skip-link" onClick={skipToMain}>
        {t("skip_to_main")}
      </a>
      <header class="topbar">
        <a class="brand" href={me ? homeFor(me) : "/"} onClick={linkClick}>
          <span class="brand-main">{t("app_title")}</span>
        </a>
        <nav>
          {me && !isReviewer && (
            <a href="/" onClick={linkClick} class={path === "/" ? "active" : ""}>
              {t("nav_fleet")}
            </a>
          )}
          {me && isReviewer && (
            <a href="/review" onClick={linkClick} class={path.startsWith("/review") ? "active" : ""}>
              {t("nav_review")}
            </a>
          )}
          {me && isAdmin && (
            <a href="/admin" onClick={linkClick} class={path === "/admin" ? "active" : ""}>
              {t("nav_admin")}
            </a>
          )}
          {me && (isAdmin || isReviewer) && (
            <a href="/audit" onClick={linkClick} class={path === "/audit" ? "active" : ""} data-testid="nav-audit">
              {t("nav_audit")}
            </a>
          )}
          <a href="/verify" onClick={linkClick} class={isVerify ? "active" : ""}>
            {t("nav_verify")}
          </a>
          <a href="/validation" onClick={linkClick} class={path === "/validation" ? "active" : ""} data-testid="nav-validation">
            {t("nav_validation")}
          </a>
        </nav>
        <div class="topbar-right">
          <button class="btn btn-small lang-toggle" onClick={() => setLang(getLang() === "ja" ? "en" : "ja")} title={t("lang_toggle_label")} lang={getLang() === "ja" ? "en" : "ja"} data-testid="lang-toggle">
            {t("lang_toggle")}
          </button>
          {me && (
            <>
              <a class="who" href="/account" onClick={linkClick} data-testid="who" title={t("account_title")}>
                {me.email} · {me.organisation.name}
              </a>
              <button class="btn btn-small" onClick={logout} data-testid="logout">
                {t("logout")}
              </button>
            </>
          )}
        </div>
      </header>
      <ConnectionBanner />
      {me && <TimeZoneNote />}
      <main id="main" tabIndex={-1}>
        {page}
      </main>
    </>
  );
}

// The skip link moves focus into the page (the hash alone scrolls, and the router owns the URL).
function skipToMain(e: MouseEvent): void {
  e.preventDefault();
  const main = document.getElementById("main");
  if (!main) return;
  const h1 = main.querySelector<HTMLElement>("h1");
  const target = h1 ?? main;
  if (target === h1) h1.tabIndex = -1;
  target.focus();
}

render(<App />, document.getElementById("app")!);

// Offline copies for the bridge (public/sw.js). Without it (an old browser, a private window) the app
// works as before, online only.
if ("serviceWorker" in navigator) void navigator.serviceWorker.register("/sw.js").catch(() => undefined);
