// History-API routing with a guard for unsaved changes (in-app navigation and leaving the page).
import { useEffect, useState } from "preact/hooks";
import { t } from "./i18n";

let dirty = false;
const listeners = new Set<(path: string) => void>();

export function setDirty(value: boolean): void {
  dirty = value;
}

export function confirmLeave(): boolean {
  if (!dirty) return true;
  if (!window.confirm(t("unsaved_confirm"))) return false;
  dirty = false;
  return true;
}

export function navigate(to: string, replace = false): void {
  if (to === location.pathname + location.search) return;
  if (!confirmLeave()) return;
  if (replace) history.replaceState(null, "", to);
  else history.pushState(null, "", to);
  listeners.forEach((f) => f(location.pathname));
}

window.addEventListener("popstate", () => {
  // The URL has already changed; put it back if the user keeps their edits.
  if (dirty && !window.confirm(t("unsaved_confirm"))) {
    history.pushState(null, "", currentPath);
    return;
  }
  dirty = false;
  currentPath = location.pathname;
  listeners.forEach((f) => f(location.pathname));
});

window.addEventListener("beforeunload", (e) => {
  if (dirty) {
    e.preventDefault();
    e.returnValue = "";
  }
});

let currentPath = location.pathname;
listeners.add((p) => (currentPath = p));

export function usePath(): string {
  const [path, setPath] = useState(location.pathname);
  useEffect(() => {
    listeners.add(setPath);
    return () => void listeners.delete(setPath);
  }, []);
  return path;
}

/** Intercepts plain left clicks on in-app links so they go through navigate(). */
export function linkClick(e: MouseEvent): void {
  const a = (e.currentTarget as HTMLElement).closest("a");
  if (!a || e.button !== 0 || e.metaKey || e.ctrlKey || e.shiftKey || a.target) return;
  e.preventDefault();
  navigate(a.getAttribute("href") ?? "/");
}

export function match(pattern: string, path: string): Record<string, string> | null {
  const p = pattern.split("/");
  const s = path.replace(/\/+$/, "").split("/");
  if (p.length !== s.length) return null;
  const params: Record<string, string> = {};
  for (let i = 0; i < p.length; i++) {
    if (p[i].startsWith(":")) params[p[i].slice(1)] = decodeURIComponent(s[i]);
    else if (p[i] !== s[i]) return null;
  }
  return params;
}
