# openapi-python-client settings for scripts/python-client.sh, each with its reason.
# The generator knows request bodies of application/json (and +json), multipart/form-data, form-urlencoded
# and application/octet-stream, and responses of those and text/*; anything else it skips with a warning.
# openapi.yaml names the true media types, so these tell the generator which known kind each other one is.
# (The content type a request sends stays the document's: these change only how the generator reads it.)
content_type_overrides:
  text/csv: application/octet-stream # upload body: the file's bytes
  audio/wav: application/octet-stream # upload body: the file's bytes
  application/pdf: application/octet-stream # report response: bytes
  image/svg+xml: text/plain # plot responses: SVG is XML text
