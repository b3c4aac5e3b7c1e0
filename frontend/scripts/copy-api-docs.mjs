// /api/docs is served by the application itself (backend/safespeed/api_docs.py) from the pinned
// swagger-ui-dist package, copied next to the app's build: never loaded from a CDN.
import { copyFileSync, mkdirSync } from "node:fs";
import { dirname, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const target = resolve(here, "../../backend/safespeed/static/app/api-docs");
mkdirSync(target, { recursive: true });
for (const file of ["swagger-ui-bundle.js", "swagger-ui.css"]) {
  copyFileSync(resolve(here, "../node_modules/swagger-ui-dist", file), resolve(target, file));
}
