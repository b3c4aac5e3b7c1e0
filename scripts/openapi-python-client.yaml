# openapi-python-client, as docs/clients.md generates the Python client of /api/v1/openapi.json.
project_name_override: safespeed-client
package_name_override: safespeed_client
# A PDF is bytes to a client: the generator reads octet-stream bodies as File.
content_type_overrides:
  application/pdf: application/octet-stream
