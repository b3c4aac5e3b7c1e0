// Form fields that show their own validation error and envelope warning under the input.
import type { ComponentChildren } from "preact";
import { useEffect, useState } from "preact/hooks";
import { t } from "../i18n";

export type FieldErrors = Record<string, string>;

function fieldId(field: string): string {
  return `f-${field.replace(/[^a-zA-Z0-9_-]/g, "-")}`;
}

export function FieldMessages({ field, error, warning }: { field: string; error?: string; warning?: string }) {
  return (
    <>
      {error && (
        <div class="field-error" id={`${fieldId(field)}-error`} data-error-for={field} role="alert">
          {error}
        </div>
      )}
      {warning && (
        <div class="field-warning" data-warning-for={field}>
          <span class="tag tag-warning">{t("warning")}</span> {warning}
        </div>
      )}
    </>
  );
}

interface FieldProps {
  field: string;
  label: string;
  error?: string;
  warning?: string;
  children: ComponentChildren;
}

export function Field({ field, label, error, warning, children }: FieldProps) {
  return (
    <div class={`field${error ? " has-error" : ""}${warning ? " has-warning" : ""}`}>
      <label for={fieldId(field)}>{label}</label>
      {children}
      <FieldMessages field={field} error={error} warning={warning} />
    </div>
  );
}

interface TextInputProps {
  field: string;
  value: string;
  onValue: (v: string) => void;
  error?: string;
  disabled?: boolean;
  type?: "text" | "email" | "password" | "search";
  autocomplete?: string;
  required?: boolean;
}

export function TextInput({ field, value, onValue, error, disabled, type = "text", autocomplete, required }: TextInputProps) {
  return (
    <input
      id={fieldId(field)}
      name={field}
      // preact's input typings split by type; all four here take the same attributes
      type={type as "text"}
      value={value}
      disabled={disabled}
      autocomplete={autocomplete}
      required={required}
      aria-invalid={error ? "true" : undefined}
      aria-describedby={error ? `${fieldId(field)}-error` : undefined}
      onInput={(e) => onValue((e.currentTarget as HTMLInputElement).value)}
    />
  );
}

/** The value a number field holds: a number, null when empty, NaN when it is not a number. */
export function parseNumber(text: string): number | null {
  const s = text.trim().replace(/,/g, ".").replace(/[０-９．]/g, (c) => (c === "．" ? "." : String.fromCharCode(c.charCodeAt(0) - 0xfee0)));
  if (s === "") return null;
  const n = Number(s);
  return Number.isFinite(n) ? n : NaN;
}

interface NumberInputProps {
  field: string;
  value: number | null;
  onValue: (v: number | null) => void;
  error?: string;
  disabled?: boolean;
  label?: string;
}

/** Keeps the typed text (so "6." or "" can be typed) and reports the parsed number on every keystroke. */
export function NumberInput({ field, value, onValue, error, disabled, label }: NumberInputProps) {
  const [text, setText] = useState(value === null || Number.isNaN(value) ? "" : String(value));
  useEffect(() => {
    // Follow outside changes (drag, reload) unless the text already means that value.
    const parsed = parseNumber(text);
    if (!(parsed === value || (parsed !== null && value !== null && Math.abs(parsed - value) < 1e-9) || (Number.isNaN(parsed) && Number.isNaN(value)))) {
      setText(value === null || Number.isNaN(value) ? "" : String(value));
    }
  }, [value]);
  return (
    <input
      id={fieldId(field)}
      name={field}
      type="text"
      inputMode="decimal"
      value={text}
      disabled={disabled}
      aria-label={label}
      aria-invalid={error ? "true" : undefined}
      aria-describedby={error ? `${fieldId(field)}-error` : undefined}
      onInput={(e) => {
        const s = (e.currentTarget as HTMLInputElement).value;
        setText(s);
        onValue(parseNumber(s));
      }}
    />
  );
}

/** The message for a server field error, with the allowed range when the API gives one. */
export function problemMessage(message: string, allowed?: string | null): string {
  return allowed ? `${message}（${t("allowed")}: ${allowed}）` : message;
}

/** Client-side check before anything is sent: empty and non-numbers. Ranges come from the API. */
export function localNumberError(value: number | null, required: boolean): string | undefined {
  if (value === null) return required ? t("required") : undefined;
  if (Number.isNaN(value)) return t("not_a_number");
  return undefined;
}

export function Banner({ kind, children }: { kind: "error" | "info" | "success" | "warning"; children: ComponentChildren }) {
  return (
    <div class={`banner banner-${kind}`} role={kind === "error" ? "alert" : "status"}>
      {children}
    </div>
  );
}

interface FilePickProps {
  id: string;
  accept: string;
  file: File | null;
  onFile: (file: File | null) => void;
  testid?: string;
}

/** A file input whose button and "no file" text speak the user's language (the browser's own speak the
 *  browser's); the input stays the focusable control, visually hidden behind its label. */
export function FilePick({ id, accept, file, onFile, testid }: FilePickProps) {
  return (
    <div class="file-pick">
      <input id={id} class="file-input" type="file" accept={accept} onChange={(e) => onFile((e.currentTarget as HTMLInputElement).files?.[0] ?? null)} data-testid={testid} />
      <label for={id} class="btn">
        {t("choose_file")}
      </label>{" "}
      <span class="muted" data-testid={testid && `${testid}-name`}>
        {file ? file.name : t("no_file_chosen")}
      </span>
    </div>
  );
}
