# Production image: the API and the browser app in one stateless process group (uvicorn workers).
# Configuration comes from the environment (SAFESPEED_*); nothing is written inside the container.

FROM node:22-bookworm-slim AS app-build
WORKDIR /src/frontend
COPY frontend/package.json frontend/package-lock.json ./
RUN npm ci --no-audit --no-fund
COPY frontend/ ./
# vite writes to ../backend/safespeed/static/app
RUN mkdir -p /src/backend/safespeed/static && npm run build

FROM python:3.11-slim-bookworm
# WeasyPrint's libraries for the PDF sheet.
RUN apt-get update \
 && apt-get install -y --no-install-recommends libpango-1.0-0 libpangoft2-1.0-0 libharfbuzz-subset0 libharfbuzz0b \
 && rm -rf /var/lib/apt/lists/*
RUN useradd --system --create-home --uid 10001 safespeed
WORKDIR /app
COPY pyproject.toml README.md alembic.ini constraints.txt ./
COPY migrations/ migrations/
COPY backend/ backend/
COPY --from=app-build /src/backend/safespeed/static/app/ backend/safespeed/static/app/
# The versions the suite last passed with (constraints.txt, as `make install` uses them).
RUN pip install --no-cache-dir -c constraints.txt . && rm -rf build backend/*.egg-info
ENV SAFESPEED_ENVIRONMENT=production \
    SAFESPEED_MIGRATIONS_DIR=/app/migrations \
    PYTHONUNBUFFERED=1
USER safespeed
EXPOSE 8000
HEALTHCHECK --interval=10s --timeout=3s --retries=3 \
  CMD python -c "import urllib.request,sys; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/readyz', timeout=2).status != 200)"
# Migrations are a separate one-shot step (docker-compose's `migrate`), so that replicas never race on them.
CMD ["sh", "-c", "exec safespeed serve --no-migrate --host 0.0.0.0 --port 8000 --workers ${SAFESPEED_WORKERS:-4}"]
