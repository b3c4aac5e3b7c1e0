import { defineConfig } from "vitest/config";
import preact from "@preact/preset-vite";

// The FastAPI service serves the build (backend/safespeed/spa.py); `npm run dev` proxies the API to it.
export default defineConfig({
  plugins: [preact()],
  build: {
    outDir: "../backend/safespeed/static/app",
    emptyOutDir: true,
    chunkSizeWarningLimit: 1500,
  },
  server: {
    proxy: {
      "/api": "http://127.0.0.1:8000",
      "/healthz": "http://127.0.0.1:8000",
    },
  },
  test: {
    include: ["src/**/*.test.ts"],
    environment: "node",
  },
});
