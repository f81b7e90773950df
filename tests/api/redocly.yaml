# Redocly CLI's recommended rules over the served OpenAPI document (ctest api.openapi_lint).
extends:
  - recommended
