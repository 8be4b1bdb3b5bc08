-- SHA-256 (hex) of the bytes of the uploaded file, as the PDF report and the recording summary show it:
-- whoever holds the file can check that this recording is that file. NULL for recordings stored before.
ALTER TABLE recordings ADD COLUMN content_sha256 TEXT;
