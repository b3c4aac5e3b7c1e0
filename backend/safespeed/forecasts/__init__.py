"""Wave forecasts for a vessel's routes and the departure planner (issue 16, part A).

Pure parts (no web or database): `geo` (the route's polyline), `series` (a forecast sampled along a
route), `formats` (GRIB2, Open-Meteo Marine JSON, CSV), `planner` (departures × the briefing). The
domain parts (models, schemas, service, providers, routes, cli) store, fetch and serve them."""
