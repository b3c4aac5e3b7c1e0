"""The framework floor for scripts/bench_http.py: a bare FastAPI `async def` route returning a fixed
small body, served by the same uvicorn as the application."""

from fastapi import FastAPI
from fastapi.responses import Response

app = FastAPI()
BODY = b'{"status":"ok"}'


@app.get("/floor")
async def floor() -> Response:
    return Response(BODY, media_type="application/json")
