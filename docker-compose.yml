# Production-like stack: PostgreSQL, a one-shot migration, and the stateless app with several workers.
# Needs in the environment (or an .env file beside this one):
#   SAFESPEED_SECRET_KEY   at least 32 random characters (e.g. `python -c "import secrets; print(secrets.token_urlsafe(48))"`)
#   POSTGRES_PASSWORD      the database password
# Put a TLS-terminating proxy in front (the session cookie is Secure). For N app replicas
# (`docker compose up --scale app=N`) drop `ports` below and let the proxy reach app:8000.
x-app: &app
  image: safespeed:latest
  build: .
  environment:
    SAFESPEED_ENVIRONMENT: production
    SAFESPEED_SECRET_KEY: ${SAFESPEED_SECRET_KEY:?set SAFESPEED_SECRET_KEY}
    SAFESPEED_DATABASE_URL: postgresql+psycopg://safespeed:${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD}@db:5432/safespeed
    SAFESPEED_PUBLIC_BASE_URL: ${SAFESPEED_PUBLIC_BASE_URL:-https://safespeed.example}
    # The proxy's address range, so that X-Forwarded-Proto/-For are believed from it only.
    SAFESPEED_FORWARDED_ALLOW_IPS: ${SAFESPEED_FORWARDED_ALLOW_IPS:-172.16.0.0/12}
    # Each worker holds up to 18 PostgreSQL connections (docs/deploy.md): replicas × workers × 18 must
    # stay under the db's max_connections below.
    SAFESPEED_WORKERS: ${SAFESPEED_WORKERS:-4}

services:
  db:
    image: postgres:16-bookworm
    command: ["postgres", "-c", "max_connections=200"]  # two app replicas of 4 workers, and headroom
    environment:
      POSTGRES_DB: safespeed
      POSTGRES_USER: safespeed
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD}
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U safespeed -d safespeed"]
      interval: 5s
      timeout: 3s
      retries: 20
    restart: unless-stopped

  migrate:
    <<: *app
    command: ["safespeed", "migrate"]
    depends_on:
      db:
        condition: service_healthy
    restart: "no"

  app:
    <<: *app
    depends_on:
      db:
        condition: service_healthy
      migrate:
        condition: service_completed_successfully
    ports:
      - "127.0.0.1:8000:8000"
    restart: unless-stopped

volumes:
  pgdata:
